#!/usr/bin/env bash
# A test certificate authority and DDS Security folders for `serve --security DIR`:
#   scripts/make_security.sh OUT NAME [NAME ...]
# makes OUT/ca/ (the CA's key and certificate: keep the key away from robots) and, for each
# NAME, OUT/NAME/ with identity_ca.pem, cert.pem, key.pem (CN=NAME), permissions_ca.pem,
# governance.p7s and permissions.p7s. The governance admits authenticated participants only
# and encrypts discovery, liveliness and every topic's data; NAME's permissions allow every
# topic on domains 0-230 (edit permissions.xml and re-sign to narrow them). One CA signs the
# identities and the documents. A real deployment keeps the CA offline and these names
# its own; this script is for tests and a first setup. Needs openssl (Debian's).
set -euo pipefail
[ $# -ge 2 ] || { echo "usage: $0 OUT NAME [NAME ...]" >&2; exit 2; }
out=$1
shift
mkdir -p "$out/ca"
ca=$out/ca
if [ ! -f "$ca/ca_key.pem" ]; then
  openssl req -x509 -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -days 3650 \
    -keyout "$ca/ca_key.pem" -out "$ca/ca_cert.pem" -subj "/O=contactfusion/CN=contactfusion test CA" 2>/dev/null
fi
sign() {  # sign XML $1 into S/MIME $2 with the CA
  openssl smime -sign -in "$1" -text -out "$2" -signer "$ca/ca_cert.pem" -inkey "$ca/ca_key.pem"
}
cat > "$ca/governance.xml" <<'XML'
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>230</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
XML
sign "$ca/governance.xml" "$ca/governance.p7s"
for name in "$@"; do
  dir=$out/$name
  mkdir -p "$dir"
  openssl req -newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes -keyout "$dir/key.pem" -out "$dir/cert.csr" \
    -subj "/O=contactfusion/CN=$name" 2>/dev/null
  openssl x509 -req -in "$dir/cert.csr" -CA "$ca/ca_cert.pem" -CAkey "$ca/ca_key.pem" -CAcreateserial -days 3650 \
    -out "$dir/cert.pem" 2>/dev/null
  rm -f "$dir/cert.csr"
  cat > "$dir/permissions.xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$name">
      <subject_name>CN=$name,O=contactfusion</subject_name>
      <validity><not_before>2020-01-01T00:00:00</not_before><not_after>2035-12-31T23:59:59</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>230</max></id_range></domains>
        <publish><topics><topic>*</topic></topics></publish>
        <subscribe><topics><topic>*</topic></topics></subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
XML
  sign "$dir/permissions.xml" "$dir/permissions.p7s"
  cp "$ca/ca_cert.pem" "$dir/identity_ca.pem"
  cp "$ca/ca_cert.pem" "$dir/permissions_ca.pem"
  cp "$ca/governance.p7s" "$dir/governance.p7s"
  echo "make_security: $dir"
done
