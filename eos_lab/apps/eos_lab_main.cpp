// eos-lab — the EOS workbench's command line. SI units; CSV with one header line to stdout, or an
// HDF5 file with -o. Materials are named by their file's stem in eos_lab/materials/ (or
// $R3D_MATERIALS, or --materials DIR), or given as a path to a .yaml file.
//
//   eos-lab describe Cu                               # every derived ambient quantity
//   eos-lab isotherm Cu --rho-max 20000               # cold curve and the T0 isotherm
//   eos-lab hugoniot Cu --up-max 3000 --points 200    # principal Hugoniot: V,rho,P,T,E,up,Us
//   eos-lab hugoniot Cu --eos mie_gruneisen           # the Steinberg Mie–Grüneisen model
//   eos-lab hugoniot Cu --rho1 8000 --T1 800          # from another initial state
//   eos-lab hugoniot Cu --plot out/cu_hugoniot.png    # P–V, Us–up and T–P with reference data
//   eos-lab isentrope Cu --from-up 1000               # release from a Hugoniot state
//   eos-lab impact Cu Al6061 --velocity 1000          # impedance match of a flyer on a target
//   eos-lab fit Al6061 --data steinberg --free t      # fit t to the Steinberg fit, write
//   Al6061_fit.yaml eos-lab fit Al6061 --data
//   ../shared/reference/hugoniot/al_mcqueen1970_mitchell1981_digitized.csv --free t,gamma_s eos-lab
//   accuracy                                  # the accuracy table of eos_lab/README.md
//
// Exit codes: 0 success, 1 bad input or a failed computation, 2 bad command line.
#include "eoslab/columns.hpp"
#include "eoslab/few_parameter.hpp"
#include "eoslab/fit.hpp"
#include "eoslab/hugoniot.hpp"
#include "eoslab/material.hpp"
#include "eoslab/mie_gruneisen.hpp"
#include "eoslab/table.hpp"
#include "r3d/common/cli.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include <sys/wait.h>
#include <unistd.h>

namespace {

struct Common {
    std::string eos = "few_parameter";
    std::string materials_dir;
    std::string output; // -o FILE.h5
    double t = NAN;     // override the material's index t
};

void add_common(CLI::App* c, Common& o, bool with_eos = true) {
    if (with_eos)
        c->add_option("--eos", o.eos, "EOS model: few_parameter or mie_gruneisen")
            ->check(CLI::IsMember({"few_parameter", "mie_gruneisen"}))
            ->capture_default_str();
    c->add_option("--materials", o.materials_dir, "Extra directory searched for <Name>.yaml");
    c->add_option("--t", o.t, "Override the generalized-Gruneisen index t of the material");
    c->add_option("-o,--output", o.output, "Write an HDF5 file instead of CSV to stdout");
}

std::vector<std::string> dirs(const Common& o) {
    return o.materials_dir.empty() ? std::vector<std::string>{}
                                   : std::vector<std::string>{o.materials_dir};
}

std::unique_ptr<eoslab::Eos> make_eos(const eoslab::Material& m, const Common& o,
                                      const std::string& which) {
    if (which == "mie_gruneisen")
        return std::make_unique<eoslab::MieGruneisenEos>(m);
    return std::make_unique<eoslab::FewParameterEos>(m, std::isnan(o.t) ? m.t : o.t);
}

void emit(const eoslab::Columns& c, const Common& o, const std::string& group) {
    if (o.output.empty())
        eoslab::write_csv(c, std::cout);
    else
        eoslab::write_h5(c, o.output, group);
}

eoslab::Columns hugoniot_columns(const eoslab::Eos& eos, const eoslab::InitialState& s1,
                                 double up_max, int n) {
    std::vector<double> ups;
    for (int i = 1; i <= n; ++i)
        ups.push_back(up_max * i / n);
    eoslab::Columns c;
    c.names = {"V", "rho", "P", "T", "E", "up", "Us"};
    c.units = {"m^3/kg", "kg/m^3", "Pa", "K", "J/kg", "m/s", "m/s"};
    c.add_row({s1.V, 1.0 / s1.V, s1.P, eos.temperature(s1.V, s1.E), s1.E, s1.u,
               eos.sound_speed(s1.V, s1.E)});
    for (const auto& s : eoslab::hugoniot(eos, s1, ups))
        c.add_row({s.V, s.rho, s.P, s.T, s.E, s.up, s.Us});
    c.attrs["material"] = eos.name();
    return c;
}

int run_plot(const std::string& material, const std::string& png, const std::string& csv_few,
             const std::string& csv_mg) {
    const std::string script = std::string(R3D_SOURCE_DIR) + "/scripts/plot_hugoniot.py";
    const std::string cmd =
        fmt::format("/usr/bin/python3 '{}' --material '{}' --few '{}' {} -o '{}'", script, material,
                    csv_few, csv_mg.empty() ? "" : fmt::format("--mg '{}'", csv_mg), png);
    r3d::log::debug("plot: {}", cmd);
    const int status = std::system(cmd.c_str());
    if (status != 0) {
        const std::string how = WIFEXITED(status)     ? fmt::format("exit {}", WEXITSTATUS(status))
                                : WIFSIGNALED(status) ? fmt::format("signal {}", WTERMSIG(status))
                                                      : fmt::format("status {}", status);
        throw std::runtime_error(fmt::format("plotting failed ({}): {}", how, cmd));
    }
    r3d::log::info("wrote {}", png);
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    CLI::App app{"eos-lab: the Reactor3D equation-of-state workbench (few-parameter solid EOS, "
                 "Hugoniots, isentropes, impacts, fits, tables)"};
    int verbose = 0;
    r3d::cli::add_common_flags(app, "eos-lab", verbose);

    // describe
    Common od;
    std::string m_describe;
    auto* describe = app.add_subcommand("describe", "Every derived ambient quantity of a material");
    describe->add_option("material", m_describe, "Material name or .yaml path")->required();
    add_common(describe, od, false);

    // list
    auto* list = app.add_subcommand("list", "List the materials on the search path");
    Common ol;
    list->add_option("--materials", ol.materials_dir, "Extra directory searched");

    // isotherm
    Common oi;
    std::string m_iso;
    double iso_rho_min = 0, iso_rho_max = 0;
    int iso_n = 100;
    auto* isotherm = app.add_subcommand("isotherm", "Cold curve (T = 0) and the T0 isotherm");
    isotherm->add_option("material", m_iso)->required();
    isotherm->add_option("--rho-min", iso_rho_min, "Lowest density, kg/m^3 (default 0.8 rho0)");
    isotherm->add_option("--rho-max", iso_rho_max, "Highest density, kg/m^3 (default 2 rho0)");
    isotherm->add_option("--points", iso_n, "Number of points")->check(CLI::Range(2, 100000));
    add_common(isotherm, oi, false);

    // hugoniot
    Common oh;
    std::string m_hug, plot_png;
    double up_max = 3000, rho1 = NAN, T1 = NAN;
    int hug_n = 200;
    auto* hug = app.add_subcommand("hugoniot", "Principal Hugoniot (or from --rho1/--T1)");
    hug->add_option("material", m_hug)->required();
    hug->add_option("--up-max", up_max, "Largest particle velocity jump, m/s")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    hug->add_option("--points", hug_n, "Number of shocked points")
        ->check(CLI::Range(1, 1000000))
        ->capture_default_str();
    hug->add_option("--rho1", rho1, "Initial density, kg/m^3 (default rho0)");
    hug->add_option("--T1", T1, "Initial temperature, K (default T0)");
    hug->add_option("--plot", plot_png,
                    "Also draw P-V, Us-up and T-P (both EOS models, reference data) to this PNG");
    add_common(hug, oh);

    // isentrope
    Common os;
    std::string m_ise;
    double from_up = NAN, from_P = NAN, rho_end = NAN;
    int ise_n = 100;
    auto* ise = app.add_subcommand("isentrope", "Release isentrope from a Hugoniot state");
    ise->add_option("material", m_ise)->required();
    auto* fu = ise->add_option("--from-up", from_up, "Hugoniot state by particle velocity, m/s");
    auto* fp = ise->add_option("--from-P", from_P, "Hugoniot state by pressure, Pa");
    fu->excludes(fp);
    ise->add_option("--rho-end", rho_end, "Release down to this density (default 0.95 rho0)");
    ise->add_option("--points", ise_n)->check(CLI::Range(2, 100000));
    add_common(ise, os);

    // impact
    Common oim;
    std::string m_a, m_b, eos_b;
    double velocity = 0;
    auto* imp = app.add_subcommand("impact", "Impedance match: flyer A at --velocity on target B");
    imp->add_option("flyer", m_a)->required();
    imp->add_option("target", m_b)->required();
    imp->add_option("--velocity", velocity, "Flyer velocity, m/s")
        ->required()
        ->check(CLI::PositiveNumber);
    add_common(imp, oim);

    // fit
    Common of;
    std::string m_fit, fit_data, fit_row, fit_out;
    std::vector<std::string> fit_free{"t"};
    auto* fitc = app.add_subcommand("fit", "Fit few-parameter EOS parameters to shock data (GSL)");
    fitc->add_option("material", m_fit)->required();
    fitc->add_option("--data", fit_data,
                     "Data file: CSV 'up,Us' (m/s), CSV 'V_over_V0,P_GPa', steinberg_1996.csv "
                     "(with --row), or 'steinberg' for the material's Steinberg fit")
        ->required();
    fitc->add_option("--row", fit_row, "Row of steinberg_1996.csv (e.g. SCG_CopperOFHC)");
    fitc->add_option("--free", fit_free, "Free parameters: t, gamma_s, Ks, gamma_e")
        ->delimiter(',')
        ->capture_default_str();
    fitc->add_option("-o,--output", fit_out,
                     "Updated material file to write (default <Name>_fit.yaml)");
    fitc->add_option("--materials", of.materials_dir, "Extra directory searched");

    auto* acc =
        app.add_subcommand("accuracy", "RMS errors against the reference shock data, unfitted and "
                                       "fitted, beside the Mie-Gruneisen model");

    // table
    Common ot;
    std::string m_tab;
    eoslab::TableSpec spec;
    auto* tab =
        app.add_subcommand("table", "HDF5 table of P, T, c on a (rho, e) grid for the solver");
    tab->add_option("material", m_tab)->required();
    tab->add_option("--n-rho", spec.n_rho, "Density points")
        ->check(CLI::Range(2, 100000))
        ->capture_default_str();
    tab->add_option("--n-e", spec.n_e, "Energy points")
        ->check(CLI::Range(2, 100000))
        ->capture_default_str();
    tab->add_option("--rho-min", spec.rho_lo,
                    "Lowest density, kg/m^3 (default max(0.5 rho0, 1.15 rho_pole))");
    tab->add_option("--rho-max", spec.rho_hi, "Highest density, kg/m^3 (default 3 rho0)");
    tab->add_option("--e-max", spec.e_max,
                    "Thermal energy range above the cold curve, J/kg (default 1e7)");
    add_common(tab, ot);

    return r3d::cli::run(app, argc, argv, verbose, [&]() -> int {
        if (*tab) {
            const auto m = eoslab::load_material(m_tab, dirs(ot));
            const auto eos = make_eos(m, ot, ot.eos);
            const auto t = eoslab::EosTable::build(*eos, spec);
            std::map<std::string, std::string> attrs{
                {"material", m.name},
                {"material_file", m.file},
                {"eos", ot.eos},
                {"created_by", std::string("eos-lab ") + R3D_VERSION}};
            if (const auto* few = dynamic_cast<const eoslab::FewParameterEos*>(eos.get())) {
                const auto& d = few->derived();
                attrs["parameters"] = fmt::format(
                    "t={:.9g}; gamma_s={:.9g}; a={:.9g}; a_x={:.9g}; V0k={:.9g} m^3/kg; "
                    "K0k={:.9g} Pa; c_vl={:.9g} J/(kg K); c_ve0={:.9g} J/(kg K^2); rho0={:.9g}; "
                    "Ks={:.9g}; beta={:.9g}; cp={:.9g}; theta_D={:.9g}; T0={:.9g}",
                    few->t(), d.gamma_s, d.a, d.a_x, d.V0k, d.K0k, d.c_vl, d.c_ve0, m.ambient.rho0,
                    m.ambient.Ks, m.ambient.beta, m.ambient.cp, m.ambient.theta_D, m.ambient.T0);
            }
            const std::string out = ot.output.empty() ? m.name + "_table.h5" : ot.output;
            t.write(out, attrs);
            r3d::log::info("wrote {}: {} x {} (rho {:g}..{:g} kg/m^3, thermal e 0..{:g} J/kg)", out,
                           t.n_rho(), t.n_e(), t.rho_lo(), t.rho_hi(), t.e_hi());
            return 0;
        }
        if (*acc) {
            fmt::print("material,data,points,rms_unfitted,t_fitted,t_stderr,rms_fitted,rms_mg\n");
            for (const auto& r : eoslab::accuracy_table())
                fmt::print("{},\"{}\",{},{:.5f},{:.4f},{:.4f},{:.5f},{:.5f}\n", r.material, r.data,
                           r.points, r.rms_unfitted, r.t_fitted, r.t_stderr, r.rms_fitted,
                           r.rms_mg);
            return 0;
        }
        if (*fitc) {
            const auto m = eoslab::load_material(m_fit, dirs(of));
            std::vector<eoslab::ShockDatum> data;
            std::string data_label = fit_data;
            if (fit_data == "steinberg") {
                const auto row = eoslab::steinberg_row_for(m.name);
                if (!row)
                    throw r3d::yaml::InputError(fmt::format(
                        "--data steinberg: no Steinberg 1996 fit is mapped for '{}'", m.name));
                data = eoslab::steinberg_samples(eoslab::read_steinberg(*row));
                data_label = "Steinberg 1996 " + *row + " sampled at up = 0.5..3 km/s";
            } else {
                data = eoslab::read_shock_data(fit_data, fit_row);
            }
            const auto r = eoslab::fit(m, data, fit_free);
            fmt::print("parameter,initial,fitted,stderr,lower,upper\n");
            for (const auto& p : r.params)
                fmt::print("{},{:.8g},{:.8g},{:.3g},{:.6g},{:.6g}\n", p.name, p.initial, p.value,
                           p.stderr_, p.lo, p.hi);
            fmt::print("\ncorrelation");
            for (const auto& p : r.params)
                fmt::print(",{}", p.name);
            fmt::print("\n");
            for (std::size_t i = 0; i < r.params.size(); ++i) {
                fmt::print("{}", r.params[i].name);
                for (double c : r.correlation[i])
                    fmt::print(",{:.4f}", c);
                fmt::print("\n");
            }
            fmt::print("\npoints,{}\niterations,{}\nrms_rel_before,{:.6g}\nrms_rel_after,{:.6g}\n",
                       r.points, r.iterations, r.rms_before, r.rms_after);
            std::vector<eoslab::ParamUpdate> ups;
            for (const auto& p : r.params) {
                if (p.name == "t")
                    ups.push_back({"few_parameter", "t", p.value, "1"});
                else if (p.name == "Ks")
                    ups.push_back({"ambient", "Ks", p.value, "Pa"});
                else if (p.name == "gamma_e")
                    ups.push_back({"ambient", "gamma_e", p.value, "J/(mol*K^2)"});
                else if (p.name == "gamma_s")
                    ups.push_back({"ambient", "beta", r.fitted.ambient.beta, "1/K"});
            }
            const std::string out = fit_out.empty() ? m.name + "_fit.yaml" : fit_out;
            eoslab::write_material_updated(
                m, ups,
                fmt::format("fitted by eos-lab fit to {} ({} points, rms {:.3g})", data_label,
                            r.points, r.rms_after),
                out);
            r3d::log::info("wrote {}", out);
            return 0;
        }
        if (*list) {
            for (const auto& n : eoslab::list_materials(dirs(ol)))
                fmt::print("{}\n", n);
            return 0;
        }
        if (*describe) {
            const auto m = eoslab::load_material(m_describe, dirs(od));
            const eoslab::FewParameterEos eos(m, std::isnan(od.t) ? m.t : od.t);
            const auto& d = eos.derived();
            const auto s = eos.state(d.V0, m.ambient.T0);
            eoslab::Columns c;
            c.names = {"quantity", "value", "unit"};
            fmt::print("quantity,value,unit\n");
            auto row = [](const char* q, double v, const char* u) {
                fmt::print("{},{:.10g},{}\n", q, v, u);
            };
            row("rho0", 1.0 / d.V0, "kg/m^3");
            row("V0", d.V0, "m^3/kg");
            row("T0", m.ambient.T0, "K");
            row("t", eos.t(), "1");
            row("c_vl", d.c_vl, "J/(kg*K)");
            row("c_ve0", d.c_ve0, "J/(kg*K^2)");
            row("gamma_s", d.gamma_s, "1");
            row("a", d.a, "1");
            row("a_x", d.a_x, "1");
            row("P_t0", d.P_t0, "Pa");
            row("V0k", d.V0k, "m^3/kg");
            row("rho0k", 1.0 / d.V0k, "kg/m^3");
            row("K0k", d.K0k, "Pa");
            row("V_max", eos.max_volume(), "m^3/kg");
            row("rho_min", 1.0 / eos.max_volume(), "kg/m^3");
            row("P_ambient", s.P, "Pa");
            row("KS_ambient", s.KS, "Pa");
            row("KT_ambient", s.KT, "Pa");
            row("c_ambient", s.c, "m/s");
            row("cv_ambient", s.cv, "J/(kg*K)");
            row("cp_ambient", s.cp, "J/(kg*K)");
            row("beta_ambient", s.beta, "1/K");
            row("gamma_ambient", s.gamma, "1");
            row("gamma_thermo_ambient", s.gamma_thermo, "1");
            row("theta_ambient", s.theta, "K");
            row("S_ambient", s.S, "J/(kg*K)");
            row("E_ambient_abs", s.E, "J/kg");
            row("Ks_input", m.ambient.Ks, "Pa");
            row("beta_input", m.ambient.beta, "1/K");
            row("cp_input", m.ambient.cp, "J/(kg*K)");
            return 0;
        }
        if (*isotherm) {
            const auto m = eoslab::load_material(m_iso, dirs(oi));
            const eoslab::FewParameterEos eos(m, std::isnan(oi.t) ? m.t : oi.t);
            const double rho0 = eos.rho0();
            const double lo = iso_rho_min > 0 ? iso_rho_min : 0.8 * rho0;
            const double hi = iso_rho_max > 0 ? iso_rho_max : 2.0 * rho0;
            eoslab::Columns c;
            c.names = {"V", "rho", "P_cold", "E_cold", "P", "E"};
            c.units = {"m^3/kg", "kg/m^3", "Pa", "J/kg", "Pa", "J/kg"};
            c.attrs["material"] = m.name;
            c.attrs["T"] = fmt::format("{:g}", m.ambient.T0);
            const double E0 = eos.derived().E_ambient;
            for (int i = 0; i < iso_n; ++i) {
                const double rho = lo + (hi - lo) * i / (iso_n - 1);
                const double V = 1.0 / rho;
                const auto st = eos.state(V, m.ambient.T0);
                c.add_row({V, rho, st.Px, st.Ex - E0, st.P, st.E - E0});
            }
            emit(c, oi, "isotherm");
            return 0;
        }
        if (*hug) {
            const auto m = eoslab::load_material(m_hug, dirs(oh));
            const auto eos = make_eos(m, oh, oh.eos);
            eoslab::InitialState s1 = eoslab::ambient_state(*eos);
            if (!std::isnan(rho1) || !std::isnan(T1))
                s1 = eoslab::state_at(*eos, std::isnan(rho1) ? eos->rho0() : rho1,
                                      std::isnan(T1) ? eos->T0() : T1);
            auto c = hugoniot_columns(*eos, s1, up_max, hug_n);
            c.attrs["eos"] = oh.eos;
            emit(c, oh, "hugoniot");
            if (!plot_png.empty()) {
                namespace fs = std::filesystem;
                const fs::path dir =
                    fs::temp_directory_path() / fmt::format("eos-lab-plot-{}", ::getpid());
                fs::create_directories(dir);
                // Removed on every way out, a failed plot or a throwing EOS included.
                struct RemoveOnExit {
                    fs::path path;
                    ~RemoveOnExit() {
                        std::error_code ec;
                        fs::remove_all(path, ec);
                    }
                } const cleanup{dir};
                const auto few = make_eos(m, oh, "few_parameter");
                const auto fc = hugoniot_columns(*few, eoslab::ambient_state(*few), up_max, hug_n);
                std::ofstream(dir / "few.csv") << [&] {
                    std::ostringstream ss;
                    eoslab::write_csv(fc, ss);
                    return ss.str();
                }();
                std::string mg_csv;
                if (m.mie_gruneisen) {
                    const eoslab::MieGruneisenEos mg(m);
                    const auto mc = hugoniot_columns(mg, eoslab::ambient_state(mg), up_max, hug_n);
                    std::ostringstream ss;
                    eoslab::write_csv(mc, ss);
                    std::ofstream(dir / "mg.csv") << ss.str();
                    mg_csv = (dir / "mg.csv").string();
                }
                const fs::path png(plot_png);
                if (png.has_parent_path())
                    fs::create_directories(png.parent_path());
                run_plot(m.name, plot_png, (dir / "few.csv").string(), mg_csv);
            }
            return 0;
        }
        if (*ise) {
            const auto m = eoslab::load_material(m_ise, dirs(os));
            const auto eos = make_eos(m, os, os.eos);
            const auto s1 = eoslab::ambient_state(*eos);
            eoslab::ShockState start;
            if (!std::isnan(from_P))
                start = eoslab::hugoniot_at_pressure(*eos, s1, from_P);
            else
                start = eoslab::hugoniot_at_up(*eos, s1, std::isnan(from_up) ? 1000.0 : from_up);
            const double V_end = 1.0 / (std::isnan(rho_end) ? 0.95 * eos->rho0() : rho_end);
            std::vector<double> Vs;
            for (int i = 0; i < ise_n; ++i)
                Vs.push_back(start.V + (V_end - start.V) * i / (ise_n - 1));
            eoslab::Columns c;
            c.names = {"V", "rho", "P", "T", "E", "up", "c"};
            c.units = {"m^3/kg", "kg/m^3", "Pa", "K", "J/kg", "m/s", "m/s"};
            c.attrs["material"] = m.name;
            c.attrs["eos"] = os.eos;
            for (const auto& s : eoslab::isentrope(*eos, start, Vs))
                c.add_row({s.V, s.rho, s.P, s.T, s.E, s.up, s.Us});
            emit(c, os, "isentrope");
            return 0;
        }
        if (*imp) {
            const auto ma = eoslab::load_material(m_a, dirs(oim));
            const auto mb = eoslab::load_material(m_b, dirs(oim));
            const auto ea = make_eos(ma, oim, oim.eos);
            const auto eb = make_eos(mb, oim, oim.eos);
            const auto r = eoslab::impact(*ea, *eb, velocity);
            eoslab::Columns c;
            c.names = {"role", "up", "P", "Us", "rho", "T", "E"};
            c.units = {"0=flyer,1=target", "m/s", "Pa", "m/s", "kg/m^3", "K", "J/kg"};
            c.attrs["flyer"] = ma.name;
            c.attrs["target"] = mb.name;
            c.attrs["velocity"] = fmt::format("{:g}", velocity);
            c.add_row({0, r.up, r.flyer.P, r.flyer.Us, r.flyer.rho, r.flyer.T, r.flyer.E});
            c.add_row({1, r.up, r.target.P, r.target.Us, r.target.rho, r.target.T, r.target.E});
            emit(c, oim, "impact");
            return 0;
        }
        return 0;
    });
}
