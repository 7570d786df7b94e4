// `nearfar compare`, `nearfar bench` and a distributed `nearfar render` (--workers/--scheduler)
// are Python (the package's nearfar/cli/); the CLI hands them over to `python -m nearfar <tool> ...`.
#pragma once

#include <string>
#include <vector>

// Replaces this process (execv) by `PYTHON -m nearfar TOOL ARGS...` and returns only on failure
// (after printing the reason to stderr), with 127.
//
// PYTHON: $NEARFAR_PYTHON if set (a path, or a name looked up in PATH); else the repository's
// virtual environment next to the build tree, <exe dir>/../../.venv/bin/python (build/apps/nearfar
// -> .venv/bin/python); else python3 from PATH. The venv's python is used by its own path (not
// the symlink's target) so that Python finds the venv.
// The package: <exe dir>/../python (build/python, where the build puts the importable package) is
// prepended to PYTHONPATH when it holds nearfar/__init__.py; otherwise an installed nearfar is used.
// The executable's directory comes from /proc/self/exe, else from argv0.
int run_python_tool(const std::string& tool, const std::vector<std::string>& args, const char* argv0);
