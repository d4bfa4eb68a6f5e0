// Copyright (c) 2026 mocap-render authors. MIT licence.
//
// mocap-render: the command line. Each subcommand registers its own arguments (app/commands.h);
// this parses them (CLI11), runs the one given and turns its outcome into an exit code. Every
// failure is printed as one line, "error: FILE:LINE:COL: what is wrong (what was expected)",
// with an exit code from ExitCode.
#include <fmt/format.h>
#include <malloc.h>
#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <new>
#include <string>
#include <system_error>
#include <vector>

#include "app/commands.h"
#include "app/exit_code.h"
#include "core/crash_cleanup.h"

namespace {

using mocap::app::ExitCode;

int Fail(ExitCode code, const std::string& message) {
    fmt::print(stderr, "error: {}\n", message);
    return static_cast<int>(code);
}

int Run(int argc, char** argv) {
    CLI::App app{
        "mocap-render: headless renderer and toolkit for motion capture (Acclaim ASF/AMC, BVH)",
        "mocap-render"};
    app.set_version_flag("--version", "mocap-render " MOCAP_VERSION);
    app.require_subcommand(1);
    app.get_formatter()->column_width(34);
    const std::vector<mocap::app::Command> commands = {
        mocap::app::AddInfoCommand(&app),    mocap::app::AddJointsCommand(&app),
        mocap::app::AddWarpCommand(&app),    mocap::app::AddConvertCommand(&app),
        mocap::app::AddRenderCommand(&app),  mocap::app::AddConcatCommand(&app),
        mocap::app::AddCompareCommand(&app), mocap::app::AddSettingsCommand(&app),
        mocap::app::AddBatchCommand(&app),   mocap::app::AddGoldenCommand(&app),
    };
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        return Fail(ExitCode::kUsage, fmt::format("{} (run 'mocap-render --help')", e.what()));
    }
    // A file-size limit (ulimit -f) must fail a write with EFBIG, reported and cleaned up, not
    // kill the process and leave its temporary file behind.
    std::signal(SIGXFSZ, SIG_IGN);
    for (const mocap::app::Command& command : commands) {
        if (!command.cli->parsed()) continue;
        auto code = command.run();
        if (!code) {
            return Fail(mocap::app::ExitCodeFor(code.error().kind()), code.error().ToString());
        }
        return *code;
    }
    return static_cast<int>(ExitCode::kUsage);
}

// Under an address-space cap (ulimit -v), glibc's per-thread malloc arenas, each reserving 64 MiB
// of address space, would use up the cap long before memory itself (a 720p render's renderer,
// encoder and sink threads made 8 of them): two arenas are shared by all threads instead.
void LimitMallocArenas() {
    struct rlimit limit {};
    if (getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY) {
        mallopt(M_ARENA_MAX, 2);
    }
}

}  // namespace

// Anything thrown past the subcommands (out of memory, a library's exception) is still one line
// and a documented exit code, never an abort. Running out of memory is an output error (exit 4):
// the exception unwinds through the command first, so its temporary output file is removed.
int main(int argc, char** argv) {
    mocap::core::InstallCrashCleanup();
    LimitMallocArenas();
    try {
        return Run(argc, argv);
    } catch (const std::bad_alloc&) {
        return Fail(ExitCode::kOutput, "out of memory (no output was kept; see README, Limits)");
    } catch (const std::system_error& e) {
        // std::thread cannot start a thread (EAGAIN) when memory or the process limit runs out.
        if (e.code() == std::errc::resource_unavailable_try_again ||
            e.code() == std::errc::not_enough_memory) {
            return Fail(ExitCode::kOutput,
                        fmt::format("out of memory or threads: {} (no output was kept)", e.what()));
        }
        return Fail(ExitCode::kInternal, fmt::format("unexpected failure: {}", e.what()));
    } catch (const std::exception& e) {
        return Fail(ExitCode::kInternal, fmt::format("unexpected failure: {}", e.what()));
    }
}
