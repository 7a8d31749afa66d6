// Where weave finds the data it ships (share/weave/<kind>) at run time: installed beside the binary, or in the build tree.
#pragma once

#include <string>

namespace weave::diag {

/// The folder of the running executable (/proc/self/exe resolved), or "" when it cannot be read.
std::string executable_dir();

/// The folder of weave's shipped data of one kind ("stdlib", "firmware"), the first of:
///  1. $`env_var`, when set and not empty (returned even if it does not exist: the user named it);
///  2. <executable_dir>/../share/weave/`kind`, the installed layout (`cmake --install`, the .deb), if it is a folder;
///  3. `build_tree`, the folder the build recorded at configure time, so that a binary run from the build tree
///     works, unless it is empty or $WEAVE_NO_BUILD_TREE is set and not empty (the install tests set it to prove
///     that an installed weave never reads the build tree);
/// else the path of 2, so that a diagnostic names where the data was looked for.
std::string data_dir(const std::string& kind, const char* env_var, const std::string& build_tree);

}  // namespace weave::diag
