#pragma once
// Sub-commands of the `mcnn` program. Each registers its options on the CLI11 app and returns the
// function to run once the command line is parsed.

#include <CLI/CLI.hpp>

#include <exception>
#include <functional>
#include <string>

namespace mcnn::apps {

/// A check for a number option: at least `min` ("must be >= 1 (got 0)"; CLI11's own range check
/// prints the whole range of a double).
inline CLI::Validator at_least(double min) {
  return CLI::Validator(
      [min](const std::string& text) {
        try {
          std::size_t used = 0;
          const double v = std::stod(text, &used);
          if (used == text.size() && v >= min) return std::string();
        } catch (const std::exception&) {
        }
        return "must be a number >= " + CLI::detail::to_string(min) + " (got " + text + ")";
      },
      ">=" + CLI::detail::to_string(min));
}

/// `mcnn learn`: stream a numeric text file through an LWPR model (predict, then update) and report.
std::function<int()> add_learn_command(CLI::App& app);

/// `mcnn dataset inverse-dynamics`: write a SARCOS-like inverse-dynamics data set of a MuJoCo arm.
std::function<int()> add_dataset_command(CLI::App& app);

/// `mcnn demo-cross`: train LWPR on the 2-D cross function and write the learned surface and the
/// receptive fields as CSV files (scripts/plot_cross.py turns them into a picture).
std::function<int()> add_cross_demo_command(CLI::App& app);

/// `mcnn replay`: drive one cerebellar circuit from a recorded CSV stream, write all its signals.
std::function<int()> add_replay_command(CLI::App& app);

/// `mcnn run`: run an experiment file.
std::function<int()> add_run_command(CLI::App& app);

/// `mcnn compare`: one comparison report of several result folders.
std::function<int()> add_compare_command(CLI::App& app);

/// `mcnn reproduce appendix-b|appendix-c`: the thesis's experiments on the MuJoCo iCub task, one
/// result folder per experiment, and a reproduction report against the thesis's numbers.
std::function<int()> add_reproduce_command(CLI::App& app);

/// `mcnn render`: one repetition of a MuJoCo experiment rendered headless (EGL) to frames and a GIF.
/// Present when the build found EGL (MCNN_HAS_RENDER).
std::function<int()> add_render_command(CLI::App& app);

}  // namespace mcnn::apps
