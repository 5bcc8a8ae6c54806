// lama_mpi: the shards of one `lama montecarlo` run as the ranks of an MPI job (optional build:
// montecarlo/CMakeLists.txt builds it only where an MPI is installed; docs/montecarlo.md).
//
//   mpirun -n 8 build/release/lama_mpi --out DIR [lama montecarlo's arguments...]
//
// Rank R of N runs `lama montecarlo ARGS --shard R/N --out DIR/shard_R`; the ranks' exit codes are
// gathered to rank 0, which merges the shards into DIR (lama merge) when every rank succeeded. The
// shards' results travel through the file system (DIR must be shared by the nodes, as on a
// cluster's scratch space); each shard's store is durable, so a failed job resubmitted with the
// same arguments resumes.

#include <mpi.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "engine/common/error.h"
#include "montecarlo/export.h"
#include "montecarlo/runner.h"

namespace {

int RunShard(std::vector<std::string> args) {
  CLI::App app{"lama_mpi", "lama_mpi"};
  app.require_subcommand(1);
  lama::cli::Runner run;
  lama::cli::RegisterMonteCarlo(app, &run);
  std::vector<const char*> argv = {"lama_mpi"};
  for (const std::string& a : args) argv.push_back(a.c_str());
  try {
    app.parse(static_cast<int>(argv.size()), const_cast<char**>(argv.data()));
    return run ? run() : 2;
  } catch (const CLI::ParseError& e) {
    std::cerr << "lama_mpi: error: " << e.what() << "\n";
    return 2;
  } catch (const lama::InputError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const lama::InfeasibleError& e) {
    std::cerr << "lama_mpi: infeasible: " << e.what() << "\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "lama_mpi: error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  std::string out;
  std::vector<std::string> args = {"montecarlo"};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc) {
      out = argv[++i];
    } else if (a != "--shard") {
      args.push_back(a);
    } else {
      ++i;  // the shard is the rank's
    }
  }
  int code = 2;
  if (out.empty()) {
    if (rank == 0) std::cerr << "lama_mpi: --out DIR is required\n";
  } else {
    const std::string dir =
        (std::filesystem::path(out) / ("shard_" + std::to_string(rank))).string();
    args.insert(args.end(), {"--shard", std::to_string(rank) + "/" + std::to_string(size), "--out",
                             dir, "--json"});
    code = RunShard(args);
  }
  std::vector<int> codes(static_cast<std::size_t>(size), 0);
  MPI_Gather(&code, 1, MPI_INT, codes.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  int result = 0;
  if (rank == 0) {
    for (int c : codes) result = result != 0 ? result : c;
    if (result == 0) {
      std::vector<std::string> dirs;
      for (int r = 0; r < size; ++r) {
        dirs.push_back((std::filesystem::path(out) / ("shard_" + std::to_string(r))).string());
      }
      try {
        std::cout << lama::montecarlo::SummaryText(lama::montecarlo::MergeRuns(dirs, out));
      } catch (const std::exception& e) {
        std::cerr << e.what() << "\n";
        result = 2;
      }
    } else {
      std::cerr << "lama_mpi: a rank failed (exit " << result << "); rerun to resume\n";
    }
  }
  MPI_Bcast(&result, 1, MPI_INT, 0, MPI_COMM_WORLD);
  MPI_Finalize();
  return result;
}
