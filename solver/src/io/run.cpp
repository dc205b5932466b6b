#include "r3d/io/run.hpp"

#include "r3d/common/log.hpp"
#include "r3d/io/checkpoint.hpp"
#include "r3d/io/output.hpp"
#include "r3d/io/scene.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <sys/resource.h>
#include <unistd.h>

namespace r3d::io {
namespace {

// What limits the step, for the progress lines: "element N", with the viscosity's share of its
// step when it is over 1 %, "contact at element N" or "the particle contact law".
std::string limiter(const time::Limiting& l) {
    if (l.element == -2)
        return "the particle contact law";
    if (l.contact)
        return fmt::format("contact at element {}", l.element);
    if (l.viscous >= 0.01)
        return fmt::format("element {}, viscosity {:.0f} %", l.element, 100.0 * l.viscous);
    return fmt::format("element {}", l.element);
}

volatile std::sig_atomic_t g_signal = 0;

extern "C" void on_signal(int sig) {
    g_signal = sig;
}

/// Installs SIGINT/SIGTERM handlers for the lifetime of a run and restores the previous ones.
class SignalGuard {
public:
    SignalGuard() {
        g_signal = 0;
        old_int_ = std::signal(SIGINT, on_signal);
        old_term_ = std::signal(SIGTERM, on_signal);
    }
    ~SignalGuard() {
        std::signal(SIGINT, old_int_);
        std::signal(SIGTERM, old_term_);
    }
    SignalGuard(const SignalGuard&) = delete;
    SignalGuard& operator=(const SignalGuard&) = delete;

private:
    void (*old_int_)(int) = SIG_DFL;
    void (*old_term_)(int) = SIG_DFL;
};

std::size_t state_bytes(const time::Solver& S) {
    auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
    const auto& N = S.nodes();
    const auto& E = S.elements();
    const auto& M = S.model().mesh;
    std::size_t b = bytes(M.x) + bytes(M.y) + bytes(M.z) + bytes(M.tets) + bytes(M.region);
    b += bytes(N.x) + bytes(N.y) + bytes(N.z) + bytes(N.vx) + bytes(N.vy) + bytes(N.vz) +
         bytes(N.mass) + bytes(N.fixed);
    b += bytes(E.volume) + bytes(E.mass) + bytes(E.energy) + bytes(E.pressure) + bytes(E.q) +
         bytes(E.sound_speed) + bytes(E.eps_p) + bytes(E.temperature) + bytes(E.material) +
         bytes(E.corner_force);
    for (const auto& s : E.s)
        b += bytes(s);
    for (const auto& m : E.strength_memo)
        b += bytes(m);
    return b + S.scratch_bytes();
}

} // namespace

std::string RunSummary::report() const {
    std::string table = timer_table;
    while (!table.empty() && table.back() == '\n')
        table.pop_back();
    const double per_tet = tets > 0 ? double(peak_rss_bytes) / double(tets) : 0.0;
    return fmt::format("peak RSS {:.1f} MB ({:.0f} bytes per tet)\n{}\n{}",
                       double(peak_rss_bytes) / 1e6, per_tet, table, fom_line());
}

std::string RunSummary::fom_line() const {
    return fmt::format("FOM tets={} cycles={} threads={} wall_s={:.3f} ns_per_tet_cycle={:.2f}",
                       tets, cycles, threads, wall_s, ns_per_tet_cycle);
}

RunSummary run_scene(const RunOptions& opt) {
    using clock = std::chrono::steady_clock;
    const auto t_start = clock::now();
    Timers timers;
    const auto id_setup = timers.id("setup"), id_output = timers.id("output");
    RunSummary sum;
    sum.threads = time::set_threads(opt.threads);
    const bool restart = !opt.restart_path.empty();

    CheckpointInfo info;
    Scene scene = [&] {
        Timers::Scope s(timers, id_setup);
        if (!restart)
            return load_scene(opt.scene_path);
        info = read_checkpoint_info(opt.restart_path);
        return parse_scene(info.scene_text, info.scene_name, info.scene_dir);
    }();
    const auto ckpt_dir = restart ? std::filesystem::absolute(opt.restart_path).parent_path()
                                  : std::filesystem::path();
    if (!opt.out_dir.empty())
        sum.out_dir = opt.out_dir;
    else if (restart)
        sum.out_dir = ckpt_dir.string();
    else
        sum.out_dir =
            (std::filesystem::path("out") / std::filesystem::path(opt.scene_path).stem()).string();
    std::unique_ptr<time::Solver> solver;
    {
        Timers::Scope s(timers, id_setup);
        try {
            solver = std::make_unique<time::Solver>(std::move(scene.model));
        } catch (const std::invalid_argument& e) { // a model the solver refuses: name the scene
            throw std::invalid_argument(fmt::format("{}: {}", scene.source_name, e.what()));
        }
        if (restart)
            restore_checkpoint(opt.restart_path, *solver);
    }
    time::Solver& S = *solver;
    S.set_timers(&timers);
    S.set_full_surface_rebuild(opt.full_surface_rebuild);
    sum.tets = static_cast<std::int64_t>(S.model().mesh.num_tets());
    sum.nodes = static_cast<std::int64_t>(S.model().mesh.num_nodes());
    sum.bytes_per_tet = state_bytes(S) / static_cast<std::size_t>(sum.tets);
    log::info("scene {}: {} bodies, {} materials, {} nodes, {} tets ({} bytes/tet), end_time "
              "{:g} s, {} frames",
              scene.source_name, S.model().bodies.size(), S.model().materials.size(), sum.nodes,
              sum.tets, sum.bytes_per_tet, scene.end_time, scene.output_times.size());
    log::info("resolved scene:\n{}", scene.resolved_yaml);
    if (restart)
        log::info("restart from {} at t {:.6e} s, cycle {}", opt.restart_path, S.time(), S.cycle());
    log::info("output to {}/; {} OpenMP thread(s); dt {:.4e} s limited by {}", sum.out_dir,
              sum.threads, S.dt(), limiter(S.limiting()));

    const Resume resume{ckpt_dir.string(), info.next_frame, S.cycle()};
    OutputWriter out(sum.out_dir, S, scene.resolved_yaml, restart ? &resume : nullptr);
    std::size_t next_frame = restart ? info.next_frame : 0;
    auto output = [&](bool force) {
        Timers::Scope s(timers, id_output);
        const bool frame_due =
            next_frame < scene.output_times.size() && S.time() >= scene.output_times[next_frame];
        if (frame_due || force) {
            out.write_frame(S);
            while (next_frame < scene.output_times.size() &&
                   S.time() >= scene.output_times[next_frame])
                ++next_frame;
        }
        if (frame_due || force || S.cycle() % scene.energy_every == 0) {
            const auto en = S.energies();
            out.write_energy(en);
            S.check_energy(en); // after the line is written, so the log shows it
        }
    };
    const auto ckpt_path = (std::filesystem::path(sum.out_dir) / "checkpoint.h5").string();
    auto checkpoint = [&](const std::string& path) {
        Timers::Scope s(timers, id_output);
        write_checkpoint(path, S,
                         {scene.source_text, scene.source_name, scene.base_dir, next_frame});
    };
    const double ck_int = scene.checkpoint_interval;
    double next_ckpt = ck_int > 0.0 ? (std::floor(S.time() / ck_int) + 1.0) * ck_int : 0.0;

    if (!restart)
        output(false);
    const bool tty = ::isatty(2) != 0;
    const double progress_every = tty ? 0.5 : opt.progress_interval_s;
    const auto cycle_start = clock::now();
    const double t_begin = S.time();
    const std::int64_t cycle_begin = S.cycle();
    auto last_progress = clock::now();
    // The cycles' figures, also for a run stopped early.
    auto summarize = [&] {
        sum.cycles = S.cycle() - cycle_begin;
        sum.final_energies = S.energies();
        sum.cycle_s = S.cycle_seconds();
        sum.ns_per_tet_cycle = sum.cycles > 0 ? 1e9 * sum.cycle_s * double(sum.threads) /
                                                    (double(sum.tets) * double(sum.cycles))
                                              : 0.0;
        sum.wall_s = std::chrono::duration<double>(clock::now() - t_start).count();
        sum.timer_table = timers.table();
        rusage ru{};
        if (::getrusage(RUSAGE_SELF, &ru) == 0)
            sum.peak_rss_bytes = static_cast<std::size_t>(ru.ru_maxrss) * 1024; // KiB on Linux
    };
    SignalGuard signals;
    try {
        while (S.time() < scene.end_time &&
               (scene.max_cycles == 0 || S.cycle() < scene.max_cycles)) {
            S.step();
            output(false);
            if (ck_int > 0.0 && S.time() >= next_ckpt) {
                checkpoint(ckpt_path);
                next_ckpt = (std::floor(S.time() / ck_int) + 1.0) * ck_int;
            }
            const bool stop = g_signal != 0 || S.cycle() == opt.stop_after_cycle;
            if (stop) {
                checkpoint(ckpt_path);
                out.finish({{"interrupted", 1.0}});
                summarize();
                throw Interrupted(
                    fmt::format("{} at t = {:.6e} s (cycle {}); checkpoint written; continue with "
                                "'reactor3d run --restart {}'",
                                g_signal == SIGTERM  ? "stopped by SIGTERM"
                                : g_signal == SIGINT ? "stopped by SIGINT"
                                                     : "stopped as asked (--stop-after)",
                                S.time(), S.cycle(), ckpt_path),
                    sum);
            }
            const auto now = clock::now();
            if (std::chrono::duration<double>(now - last_progress).count() >= progress_every) {
                last_progress = now;
                const double wall = std::chrono::duration<double>(now - cycle_start).count();
                const double done = S.time() - t_begin;
                double eta = done > 0.0 ? wall * (scene.end_time - S.time()) / done : 0.0;
                if (scene.max_cycles > 0) // whichever stop comes first
                    eta = std::min(eta, wall * double(scene.max_cycles - S.cycle()) /
                                            double(S.cycle() - cycle_begin));
                const double rate = double(S.cycle() - cycle_begin) * double(sum.tets) / wall;
                log::info("t {:.4e} s ({:.1f}%) cycle {} dt {:.3e} s ({}) ETA {:.0f} s, "
                          "{:.3g} tet-cycles/s",
                          S.time(), 100.0 * S.time() / scene.end_time, S.cycle(), S.dt(),
                          limiter(S.limiting()), eta, rate);
            }
        }
    } catch (const time::BlowUp&) {
        out.write_frame(S); // the state that failed, for post-mortem
        out.write_energy(S.energies());
        const auto path = (std::filesystem::path(sum.out_dir) / "blowup_checkpoint.h5").string();
        checkpoint(path);
        out.finish({{"blow_up", 1.0}});
        log::error("final frame written to {}/results.h5, state to {}", sum.out_dir, path);
        throw;
    }
    // The end state is always a frame (also when max_cycles stopped the run before end_time).
    if (out.frames() == 0 || next_frame < scene.output_times.size() || S.time() < scene.end_time)
        output(true);
    summarize();
    {
        Timers::Scope s(timers, id_output);
        out.finish({{"fom_tets", double(sum.tets)},
                    {"fom_cycles", double(sum.cycles)},
                    {"fom_threads", double(sum.threads)},
                    {"fom_wall_s", sum.wall_s},
                    {"fom_ns_per_tet_cycle", sum.ns_per_tet_cycle},
                    {"bytes_per_tet", double(sum.bytes_per_tet)},
                    {"final_total_error_rel", sum.final_energies.total_error_rel}});
    }
    summarize();
    log::info("done: t {:.4e} s after {} cycles; energy error {:+.3e}; {} frames in {}/", S.time(),
              S.cycle(), sum.final_energies.total_error_rel, out.frames(), sum.out_dir);
    return sum;
}

} // namespace r3d::io
