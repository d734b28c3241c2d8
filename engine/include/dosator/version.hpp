#pragma once
namespace dosator {
// "<project version> (git <describe --dirty>)" of the sources this program was built from: written into
// every bed and trace (program_version). Generated at every build (engine/version.cmake), not at configure
// time, so a rebuild after a commit or an edit names the new state.
extern const char* const version;
} // namespace dosator
