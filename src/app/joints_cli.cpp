// Copyright (c) 2026 mocap-render authors. MIT licence.
#include <CLI/CLI.hpp>
#include <map>
#include <memory>

#include "app/commands.h"
#include "spec/flag_reader.h"

namespace mocap::app {

Command AddJointsCommand(CLI::App* app) {
    struct Args {
        JointsOptions options;
        std::optional<spec::FlagReader> flags;
    };
    auto args = std::make_shared<Args>();
    JointsOptions& o = args->options;
    CLI::App* cmd = app->add_subcommand(
        "joints", "Write world joint positions (metres) per output frame as CSV or JSON");
    cmd->add_option("skeleton", o.asf_path, "ASF skeleton file")->required();
    cmd->add_option("motion", o.amc_path, "AMC motion file")->required();
    const std::map<std::string, JointsOptions::Format> formats = {
        {"csv", JointsOptions::Format::kCsv}, {"json", JointsOptions::Format::kJson}};
    cmd->add_option("--format", o.format, "Output format: csv or json (default csv)")
        ->transform(CLI::CheckedTransformer(formats, CLI::ignore_case));
    cmd->add_option("--precision", o.precision, "Digits after the decimal point")
        ->capture_default_str();
    cmd->add_option("-o,--output", o.output_path,
                    "Output file ('-' = standard output); written to a temporary name and "
                    "renamed when complete")
        ->capture_default_str();
    args->flags.emplace(cmd, spec::kJointsCommand);
    return {cmd, [args]() -> core::Expected<int> {
                spec::RenderSpec spec;
                spec.actors.front().ball.enabled = false;  // joints adds the ball when asked
                std::vector<spec::Origin> given;
                MOCAP_TRY(args->flags->Apply({&spec, &spec.actors.front()}, &given));
                args->options.load = spec.actors.front().load;
                args->options.warp = spec.actors.front().warp;
                args->options.ball = spec.actors.front().ball;
                args->options.frames = spec.output.frames;
                MOCAP_TRY(RunJoints(args->options));
                return 0;
            }};
}

}  // namespace mocap::app
