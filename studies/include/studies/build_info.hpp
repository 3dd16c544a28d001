#pragma once

// The build's source revision (`git describe --always --dirty`), for the
// provenance of outputs and reports; regenerated at every build.
namespace studies {
const char* build_id();
}
