// eva: offline analysis of quadrotor trajectories with the EVA planner.
// Exit codes: 0 success, 1 a completed run with a negative verdict, 2 bad
// input or usage.
#include <CLI/CLI.hpp>
#include <iostream>

#include "commands.h"
#include "eva/common/error.h"

int main(int argc, char** argv) {
  CLI::App app{
      "eva: what would the EVA planner have planned here, and how does it compare with "
      "what was flown?"};
  app.require_subcommand(1);
  CLI::App* map = app.add_subcommand("map", "Load, inspect, query, draw and generate maps");
  map->require_subcommand(1);
  eva::cli::AddMapGen(map);
  eva::cli::AddMapInfo(map);
  eva::cli::AddMapQuery(map);
  eva::cli::AddMapSlice(map);
  int exit_code = 0;
  CLI::App* plan = app.add_subcommand("plan", "Plan with the EVA planner's layers");
  plan->require_subcommand(1);
  eva::cli::AddPlanReference(plan, &exit_code);
  eva::cli::AddPlanLocal(plan, &exit_code);
  eva::cli::AddFly(&app, &exit_code);
  eva::cli::AddCompare(&app);
  eva::cli::AddAblate(&app);
  eva::cli::AddBench(&app, &exit_code);
  eva::cli::AddReplan(&app, &exit_code);
  eva::cli::AddLog(&app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  } catch (const eva::Error& e) {
    std::cerr << "eva: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "eva: internal error: " << e.what() << "\n";
    return 3;
  }
  return exit_code;
}
