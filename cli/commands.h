// The subcommands of the `eva` executable. Each Add* function registers its
// subcommand on `parent`; the callback parses nothing itself, calls the
// library and formats the result. Errors are thrown as eva::Error and turned
// into exit code 2 by main.cc.
#pragma once

#include <CLI/CLI.hpp>

namespace eva::cli {

void AddMapGen(CLI::App* parent);
void AddMapInfo(CLI::App* parent);
void AddMapQuery(CLI::App* parent);
void AddMapSlice(CLI::App* parent);
// Commands whose run can complete with a negative verdict set *exit_code (1).
void AddPlanReference(CLI::App* parent, int* exit_code);
void AddPlanLocal(CLI::App* parent, int* exit_code);
void AddFly(CLI::App* parent, int* exit_code);
void AddCompare(CLI::App* parent);
void AddAblate(CLI::App* parent);  // ablate and merge
void AddBench(CLI::App* parent, int* exit_code);
void AddReplan(CLI::App* parent, int* exit_code);
void AddLog(CLI::App* parent);  // log info, log convert, log formats

}  // namespace eva::cli
