#pragma once
/// @file
/// DDS Security (OMG DDS-Security 1.1 through Cyclone's authentication, access-control and
/// cryptography plugins) for a participant, from one folder per participant:
///
///   identity_ca.pem      the CA that signs every participant's certificate
///   cert.pem, key.pem    this participant's identity certificate and private key
///   permissions_ca.pem   the CA that signs governance and permissions (may be the same CA)
///   governance.p7s       the domain's rules (signed): who may join, what is encrypted
///   permissions.p7s      what this participant may publish and subscribe to (signed)
///
/// A participant without a certificate of the identity CA cannot discover a secured one,
/// so it can neither publish into its topics nor read them. `scripts/make_security.sh`
/// makes a test CA and such folders.

#include <string>
#include <vector>

#include <dds/dds.h>

namespace contactfusion::dds {

/// The files a security folder must hold, in the order above.
const std::vector<std::string>& SecurityFileNames();

/// Participant QoS carrying the security properties for the folder `dir`.
/// @throws DdsError naming the missing file, or saying that this Cyclone DDS build has no
///         security plugins.
dds_qos_t* CreateSecurityQos(const std::string& dir);

}  // namespace contactfusion::dds
