// Where a program finds the files installed with the package (the plotting scripts): from its
// own place, so that an installed tree works wherever it was installed and no path into the
// source tree is compiled in.
#pragma once

#include <string>

namespace ompl_ddp::util {

/// The running program's file, read from /proc/self/exe; empty where it cannot be read.
std::string executablePath();

/// The package's data file `name` (e.g. "plot_studies.py") for the program `exe`: the build
/// tree's copy beside it (<dir of exe>/share/ompl_ddp/<name>, for build/ddp) where there is one,
/// else the installed one (<prefix>/share/ompl_ddp/<name> for <prefix>/bin/ddp), which is
/// returned even when it does not exist, so that the error of whatever opens it names the
/// place the file belongs.
std::string packageDataFile(const std::string& name, const std::string& exe = executablePath());

}  // namespace ompl_ddp::util
