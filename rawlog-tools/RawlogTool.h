/* Multi-sensor place recognition (placerec). */
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace placerec::rawlog_tool
{
/** A subcommand: `args` are the arguments after its name; output goes to
 * `out`. Errors are thrown (UsageError, InputError, ...), the dispatcher
 * prints them. */
using Subcommand = int (*)(const std::vector<std::string>& args, std::ostream& out);

int importKitti(const std::vector<std::string>& args, std::ostream& out);
int importClouds(const std::vector<std::string>& args, std::ostream& out);
int info(const std::vector<std::string>& args, std::ostream& out);
int annotate(const std::vector<std::string>& args, std::ostream& out);
int simulate(const std::vector<std::string>& args, std::ostream& out);

/** `placerec-rawlog SUBCOMMAND ...`: dispatches through the table in
 * RawlogTool.cpp; returns the process exit code (0 ok, 1 bad input or
 * failure, 2 usage error). */
int run(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace placerec::rawlog_tool
