#pragma once
// Where the `mcnn` program finds its Python scripts and shipped experiment files: the source tree it
// was built from, else the installed share folder (share/mcnn).

#include <string>
#include <vector>

namespace mcnn::apps {

/// The path of scripts/<name> (source tree first, then share/mcnn/scripts); empty if neither exists.
std::string find_script(const std::string& name);

/// The path of examples/<relative> (source tree first, then share/mcnn/examples); empty if neither exists.
std::string find_example(const std::string& relative);

/// Runs `python3 SCRIPT ARGS...` (the system Python, which has Debian's matplotlib); returns its
/// exit status, or −1 when the script is not found.
int run_python_script(const std::string& name, const std::vector<std::string>& args);

}  // namespace mcnn::apps
