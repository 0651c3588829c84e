#pragma once
/// @file
/// `contactfusion serve`: the prediction server on DDS until SIGINT or SIGTERM
/// (predictor/server/README.md has the topics).

#include <iosfwd>

#include "contactfusion/server/prediction_server.hpp"

namespace contactfusion::predictor {

/// @return 0 after a clean stop; 2 for a bad config, name or DDS failure (nothing served);
///         1 when the recording could not be written whole.
int RunServe(server::ServerOptions options, std::ostream& out, std::ostream& err);

}  // namespace contactfusion::predictor
