"""Rule report: report.md of the paper's study, our numbers beside those of Bizon, Shattuck,
Swift & Swinney, *Velocity correlations in driven two-dimensional granular media* (1999): the
box-size study (T, Z, G, the fit of G(L), collision velocities, correlations at contact), the
elastic hard-disk check, the flow-field ratios, the velocity structure factors with their
Ornstein-Zernike fits, the figures, the differences from the paper, the sanity checks and the
run times. The check_report rule fails the workflow when a sanity check fails (the report is
kept).

Units: lengths sigma, velocities v0, time sigma/v0, temperature m v0^2."""
import math
import os
import sys
import time

sys.path.insert(0, snakemake.scriptdir)
from structure_fit import independent_of_box, read_table, versus_box  # noqa: E402
from driven_check import read_table as read_check  # noqa: E402
from report_parts import analysis_times_section, few_blocks_caveat, figures_section, fmt, run_times_section  # noqa: E402
from results import collisions_and_particles, steady_temperature  # noqa: E402
import study as study_config  # noqa: E402

ENSKOG_NU = 1.8525  # Enskog's kinematic shear viscosity of hard disks at nu = 0.5 and T = 1 [sigma v0]
ELASTIC_Z = 4.10636
ELASTIC_G = 1.55318
PAPER_FITS = {"all": (1.3, -0.04), "largest=3": (1.295, -0.038)}
PAPER_FLOW_RATIOS = {"white-noise": 0.2, "accelerated": 0.27, "boltzmann": 0.008, "elastic": 0.008}
PAPER_T = {52.6: 28.0, 420.8: 32.0}
# The flow-field ratio of uncorrelated velocities over 100 frames of N centres, with the default
# grid (bin 1, extent 10) at nu = 0.5, is about FLOOR_100 / sqrt(N): measured for elastic disks
# (docs/physics.md, "Noise floor of the ratio"); it falls as 1 / sqrt(N frames).
FLOOR_100 = 0.24
SHORT_RUN = 1e4  # collisions per particle below which box-to-box differences in G are noise


def option_value(options, name, default):
    words = [str(o) for o in options]
    return float(words[words.index(name) + 1]) if name in words else default


def attr(obj, name):
    value = obj.attrs[name]
    if isinstance(value, bytes):
        return value.decode()
    return value.item() if hasattr(value, "item") else value


def differences(box_lengths, runs, fits, fit_names, ratios, flow_bin):
    """The report's comparison with the paper in words, from this study's numbers."""
    out = []
    lengths = ", ".join(f"{length:.0f}" for length in box_lengths)
    out.append(f"- Run length: the paper does not give its run lengths; ours are {lengths} collisions per "
               "particle (equilibration included, per seed) for the boxes, smallest first (section Run times, at the end).")
    if min(box_lengths) < SHORT_RUN:
        out.append("  Box-to-box differences in G of a few 0.01 need long runs: a study this short is a smoke "
                   "test of the pipeline, not a measurement.")
    if fits:
        for k, name in enumerate(fit_names):
            pa, pb = PAPER_FITS.get(name, (float("nan"), float("nan")))
            out.append(f"- Fit '{name}': a is {(fits['a'][k] - pa) / fits['a_error'][k]:+.1f} and b "
                       f"{(fits['b'][k] - pb) / fits['b_error'][k]:+.1f} of our standard errors from the paper's "
                       f"values (the paper quotes none), chi^2/dof = {fits['chi2_per_dof'][k]:.2g}.")
    unconverged = [f"{box:.1f}" for box, ok in zip(runs["L"], runs.get("G_error_converged", [])) if ok == 0]
    if "G_error_converged" in runs and not unconverged:
        blocks = ", ".join(f"{int(b)}" for b in runs["blocks"]) if "blocks" in runs else "?"
        others = [f"{box:.1f}" for box, ok in zip(runs["L"], runs["errors_converged"]) if ok == 0]
        which = "every error bar" if not others else "G's error bar"
        out.append(f"- Error bars: {which} of every box passes the blocking check of gran-analyze pressure "
                   f"(data-schema/results/pressure.md), with {blocks} blocks per seed, smallest box first."
                   + (f" In L = {', '.join(others)} the errors of other quantities (the run's warning in "
                      "logs/analyses/pressure.log names them) still fail it." if others else "")
                   + few_blocks_caveat(runs))
    if unconverged:
        out.append(f"- Error bars: in the box{'es' if len(unconverged) > 1 else ''} L = "
                   f"{', '.join(unconverged)} G's error bar (marked * above) has not converged by the blocking check of gran-analyze "
                   "pressure (data-schema/results/pressure.md): the blocks are short for the correlation time of "
                   "the slow long-wavelength flows, which grows with the box, so it is too small and "
                   "the fits' chi^2/dof overstates the misfit. Longer runs of those boxes would give honest ones "
                   "(the result file's run<i>/blocking table shows how the errors grow with the block length).")
    t_first, t_last = runs["T"][0], runs["T"][-1]
    out.append(f"- Temperature: with one kick for all boxes the paper's T rises from 28 to 32 between L = 52.6 "
               f"and 420.8; ours rises from {t_first:.3g} to {t_last:.3g} over the boxes of this study. It rises "
               "for the reason the paper gives: in larger boxes the velocities of colliding pairs are more "
               "correlated, they approach more slowly relative to T (<v_c^2>/T in the table), and each "
               "collision dissipates less; the size of the rise depends on forcing details the paper leaves "
               "to its reference.")
    out.append("- Forcing details: the paper defers the bath rules to Bizon et al., PRE 60, 4340 (1999); we use "
               "the project's definitions (docs/physics.md): two kicks of fixed magnitude per "
               "collision to other randomly chosen particles; one re-drawn Maxwellian particle per collision; "
               "acceleration directions re-drawn after every collision. The bath constants for T = 1.05 were "
               "calibrated by short runs (calibration/*/trials.tsv).")
    words = []
    for bath, paper in PAPER_FLOW_RATIOS.items():
        ours = ratios[bath][0]
        words.append(f"{bath} {ours:.3g} (paper {paper:g})")
    out.append("- Flow-field ratios: " + ", ".join(words) + ". They depend on the grid bin "
               f"({flow_bin:g} sigma here) and on how many frames are averaged: the elastic ratio is set by noise "
               "and falls as frames are added, and the Boltzmann bath's ratio depends on how many particles it "
               "re-draws per collision. The paper states neither, so only the ordering (white noise and "
               "accelerated far above Boltzmann and elastic) is a like-for-like comparison. How the ratios "
               "depend on the bin, the frames, N and the baths' rules is measured in docs/physics.md "
               "(\"What the flow-field ratio depends on\").")
    out.append("")
    return out


def box_dependence(name, test, unit):
    """One sentence: whether the fitted quantity `name` depends on L, from versus_box's test."""
    words = (f"One {name} for all {test['boxes']} boxes, {fmt(test['mean'], test['mean_error'], 3)}{unit} "
             f"(weighted mean), gives chi^2 = {test['chi2']:.3g} for {test['dof']} degree(s) of freedom "
             f"(p = {test['p']:.2g})")
    if math.isfinite(test["slope"]):
        words += (f"; the weighted line {name} = c + s ln(L/sigma) has s = {fmt(test['slope'], test['slope_error'], 3)}"
                  f"{unit}, {test['slope'] / test['slope_error']:+.1f} standard errors from 0")
    if independent_of_box(test):
        return words + f": {name} does not depend on L within these errors."
    return words + f": {name} depends on L beyond these errors (p < 0.05 or a slope of 2 standard errors or more)."


def structure_section(config, results):
    """Section 4: S_par/T and S_perp/T at the smallest k and the Ornstein-Zernike fit per box,
    and whether its xi and B depend on L."""
    import h5py
    rows = read_table(results["structure-fit"])
    smallest = {}
    with h5py.File(results["structure"], "r") as f:
        for row in rows:
            table = f[f"{row['run']}/structure"]
            first = int(next(i for i, n in enumerate(table["wave_vectors"][()]) if n > 0))
            smallest[row["run"]] = [(table[f"s_{a}_over_T"][first], table[f"s_{a}_over_T_error"][first])
                                    for a in ("par", "perp")]
    k_max = config["report"]["structure_fit_k_max"]
    lines = ["## 4. Velocity structure factors (white noise, the boxes of section 1)", "",
             "S_par(k)/T and S_perp(k)/T (gran-analyze structure; data-schema/results/structure.md) are 1 at "
             "every k for elastic disks. Ornstein-Zernike fit: S_perp(k)/T = 1 + A / (1 + (k xi)^2) = "
             f"1 + B / (k^2 + xi^-2) over the bins from k = 2 pi/L to k = {k_max:g}/sigma, weighted by their "
             "block errors, parameter errors widened by sqrt(chi^2/dof) where it exceeds 1 (workflow/scripts/structure_fit.py, results/structure-fit.tsv). B (sigma^-2) is the "
             "amplitude of the 1/k^2 rise; where 1/xi^2 is not resolved (less than 2 standard errors above 0) "
             "S_perp keeps rising as 1/k^2 down to the box's smallest k, and only a lower bound on xi is given.", "",
             "| L (sigma) | N | seeds | S_par/T, S_perp/T at k = 2 pi/L | fit k range (1/sigma) | bins | B | A | "
             "xi (sigma) | chi^2/dof |", "|---|---|---|---|---|---|---|---|---|---|"]
    for row in rows:
        (par, par_err), (perp, perp_err) = smallest[row["run"]]
        head = (f"| {row['L']:.1f} | {row['N']} | {row['seeds']} | {fmt(par, par_err, 3)}, {fmt(perp, perp_err, 3)} | "
                f"{row['k_min']:.3g} - {row['k_max']:.3g} | {row['points']} | ")
        if row["status"] == "ok":
            lines.append(head + f"{fmt(row['B'], row['B_error'], 3)} | {fmt(row['A'], row['A_error'], 3)} | "
                         f"{fmt(row['xi'], row['xi_error'], 3)} | {row['chi2_per_dof']:.3g} |")
        elif row["status"] == "xi unresolved":
            lines.append(head + f"{fmt(row['B'], row['B_error'], 3)} | - | > {row['xi_lower']:.3g} | "
                         f"{row['chi2_per_dof']:.3g} |")
        else:
            lines.append(head + f"{row['status']} | - | - | - |")
    lines.append("")
    words = []
    xi_test = versus_box(rows, "xi")
    unresolved = [f"{r['L']:.1f}" for r in rows if r["status"] == "xi unresolved"]
    if unresolved:
        words.append(f"In the box{'es' if len(unresolved) > 1 else ''} L = {', '.join(unresolved)} xi is beyond "
                     "the reach of the fit (lower bound in the table).")
    if xi_test is None:
        words.append("Fewer than two boxes resolve xi, so the fits say nothing about whether xi depends on L.")
    else:
        words.append(box_dependence("xi", xi_test, " sigma"))
        small = [f"{r['L']:.1f}" for r in rows if r["status"] == "ok" and r["xi"] * r["k_min"] > 1.0]
        if small:
            words.append(f"In the box{'es' if len(small) > 1 else ''} L = {', '.join(small)} xi exceeds L/(2 pi): "
                         "the saturation of S_perp lies below the box's smallest k, so xi there is set by how far "
                         "the fit reaches, not measured inside the box.")
    b_test = versus_box(rows, "B")
    if b_test is not None:
        words.append(box_dependence("B", b_test, " sigma^-2"))
        same = independent_of_box(b_test) and (xi_test is None or independent_of_box(xi_test))
        words.append("In k-space the data therefore " + ("agree with" if same else "do not support") +
                     " the paper's claim that the correlations are essentially independent of the simulated "
                     "area" + (" (xi and B tested)." if xi_test is not None else " (B tested)."))
    fitted = [r["chi2_per_dof"] for r in rows if r["status"] in ("ok", "xi unresolved")]
    if fitted and max(fitted) > 1:
        words.append(f"The fits' chi^2/dof reach {max(fitted):.3g}: where it exceeds 1 the errors of B, A and xi "
                     "are widened by sqrt(chi^2/dof), so that the form's misfit is not read as a difference "
                     "between boxes.")
    lines += [" ".join(words), ""]
    return lines


def flow_sweep_section(summary, figure, output):
    """The flow-sweep study's summary.md (its title as a subsection) and its figure, relative to
    the report."""
    text = open(summary).read().splitlines()
    title = text[0].lstrip("# ") if text and text[0].startswith("# ") else "Flow-field ratio sweep"
    figure_path = os.path.relpath(figure, os.path.dirname(os.path.abspath(output)) or ".")
    return ([f"### {title}", "", f"From {summary}.", ""] + text[1:] +
            ["", f"![flow-field ratio of the sweep against the reference]({figure_path})", ""])


def noise_floor(table, flow_bin, flow_extent):
    """The ratio of uncorrelated velocities over the table's centres and frames (FLOOR_100), NaN
    for a grid other than the default one it was measured on."""
    if flow_bin != 1.0 or flow_extent != 10.0:
        return math.nan
    return FLOOR_100 / math.sqrt(attr(table, "centres") / 100.0)  # centres summed over frames


def currents_section(config, results):
    """Section 5: the shear viscosity of each box's current decay, and the fluctuating-hydrodynamics
    check of the 1/k^2 rise of S_perp (results/driven-check.tsv, workflow/scripts/driven_check.py)."""
    import h5py
    rows = read_check(results["driven-check"])
    k0 = {}
    with h5py.File(results["currents"], "r") as f:
        for row in rows:
            table = f[f"{row['run']}/viscosity"]
            k0[row["run"]] = (attr(table, "k0"), attr(table, "nu_k0"), attr(table, "nu_k0_error"))
    k_max = config["report"]["structure_fit_k_max"]
    lines = ["## 5. Shear viscosity and the driven check (white noise, the boxes of section 1)", "",
             "nu(k) from the decay C_perp(k, t) = C_perp(k, 0) exp(-nu k^2 t) of the transverse momentum density "
             "(gran-analyze currents; data-schema/results/currents.md): at the smallest shell k0 = 2 pi/L, and the "
             f"weighted mean over the shells with k <= {k_max:g}/sigma whose decay the fit resolved. Enskog: "
             f"elastic hard disks at this T, {ENSKOG_NU} sqrt(T). Driven check: with the bath's kicks as a "
             "momentum noise independent from particle to particle, linear hydrodynamics predicts "
             "S_perp(k)/T - 1 = B/k^2 with B = Q / (2 nu T), Q the energy injected per particle and unit time "
             "(the runs' interval_energy_injected), nu the mean above; B measured is section 4's. nu implied "
             "is the viscosity for which the prediction gives the measured B.", "",
             "| L (sigma) | T | nu at k0 (k0) | nu, mean (shells) | Enskog | Q | B predicted | B measured | "
             "measured / predicted | nu implied |", "|---|---|---|---|---|---|---|---|---|---|"]
    for row in rows:
        k, nu0, nu0_error = k0[row["run"]]
        mean = (f"{fmt(row['nu'], row['nu_error'], 3)} ({row['nu_shells']})" if row["nu_shells"] else "-")
        predicted = fmt(row["B_predicted"], row["B_predicted_error"], 3) if row["status"] == "ok" else row["status"]
        ratio = fmt(row["B_ratio"], row["B_ratio_error"], 3) if row["status"] == "ok" else "-"
        lines.append(f"| {row['L']:.1f} | {row['T']:.4g} | {fmt(nu0, nu0_error, 3)} ({k:.3g}) | {mean} | "
                     f"{ENSKOG_NU * math.sqrt(row['T']):.3g} | {fmt(row['Q'], row['Q_error'], 4)} | {predicted} | "
                     f"{fmt(row['B'], row['B_error'], 3)} | {ratio} | {fmt(row['nu_implied'], row['nu_implied_error'], 3)} |")
    lines.append("")
    checked = [r for r in rows if r["status"] == "ok"]
    if checked:
        agree = [r for r in checked if abs(r["B_ratio"] - 1) <= 2 * r["B_ratio_error"]]
        low, high = min(r["B_ratio"] for r in checked), max(r["B_ratio"] for r in checked)
        if len(agree) == len(checked):
            lines.append(f"In every box checked the measured B agrees with the prediction within 2 standard errors "
                         f"(ratios {low:.3g} to {high:.3g}).")
        else:
            lines.append(f"The measured B is {low:.3g} to {high:.3g} times the prediction "
                         f"({len(checked) - len(agree)} of {len(checked)} boxes beyond 2 standard errors): "
                         "with these viscosities, linear fluctuating hydrodynamics "
                         + ("underestimates" if low > 1 else "overestimates" if high < 1 else "does not describe")
                         + " the transverse flows. Equivalently, the measured B requires the viscosity in the last "
                         "column instead of the current decay's."
                         + (" The current decay is a fit of one exponential; a decay faster than viscous (for "
                            "example the advection of a mode by the other modes' flows) gives a nu above the one "
                            "that damps the flows." if low > 1 else ""))
        lines.append("")
    return lines


def write_report(config, inputs, output):
    """Writes report.md, our numbers beside the paper's."""
    import h5py
    import numpy as np
    results = dict(inputs.items())
    kick = float(open(inputs.kick).read())
    kick_particles = config["calibrations"][config["report"]["kick"]]["sim"]["particles"]
    runs_of = {name: [f"runs/{name}/seed{s}.h5md" for s in study_config.seeds(point)]
               for name, point in config["runs"].items()}
    vortex_options = config["analyses"]["vortex-white-noise"]["options"]
    flow_bin = option_value(vortex_options, "--bin", float("nan"))
    flow_extent = option_value(vortex_options, "--extent", float("nan"))
    l0 = option_value(config["analyses"]["pressure"]["options"], "--l0", float("nan"))
    lines = [f"# gran report ({config['study']} study)", "",
             f"Produced by the gran workflow (workflow/Snakefile) on {time.strftime('%Y-%m-%d %H:%M')}. "
             "Paper: Bizon, Shattuck, Swift & Swinney, *Velocity correlations in driven two-dimensional granular "
             "media* (1999). Units: sigma, v0, m. Error bars are one standard error from block averages (of an ensemble: blocks within each seed).", ""]
    failed = []

    with h5py.File(results["pressure"], "r") as f:
        runs = {k: f["runs"][k][()] for k in f["runs"].keys()}
        fits = {k: f["fit"][k][()] for k in f["fit"].keys()} if "fit" in f else None
        fit_names = [attr(f["fit"], f"range_{i}") for i in range(len(fits["a"]))] if fits else []
    with h5py.File(results["collisions"], "r") as f:
        hellinger = [attr(f[f"run{i}/collisions"], "hellinger_vc") for i in range(len(runs["L"]))]
        vc2 = [(attr(f[f"run{i}/collisions"], "vc2_over_T"), attr(f[f"run{i}/collisions"], "vc2_over_T_error"))
               for i in range(len(runs["L"]))]
    contact = []
    with h5py.File(results["corr"], "r") as f:
        for i in range(len(runs["L"])):
            table = f[f"run{i}/correlation"]
            # The contact bin: the first whose lower edge is at sigma (a pair caught exactly in
            # contact can sit a rounding error below sigma and land in the bin before).
            lower, par, perp = table["r_lower"][()], table["par_over_T"][()], table["perp_over_T"][()]
            first = int(np.argmax(lower >= 1.0 - 1e-9))
            contact.append((lower[first], par[first], perp[first]))

    lines += ["## 1. Box-size study (white noise, nu = 0.5, T ~ 30)", "",
              f"One kick magnitude dv = {kick:.4g} v0 for every box (calibrated for T = 30 at N = "
              f"{kick_particles}), as the paper's T varies between boxes.", "",
              "| L (sigma) | N | seeds | T (ours) | T (paper) | Z | G | G_omega | <v_c^2>/T (elastic 6) | "
              "distance from elastic P(v_c) | par/T, perp/T at contact |",
              "|---|---|---|---|---|---|---|---|---|---|---|"]
    def mark(i):
        """* after an error bar that the blocking check finds not converged."""
        return "*" if "G_error_converged" in runs and runs["G_error_converged"][i] == 0 else ""

    for i, box in enumerate(runs["L"]):
        paper_t = next((f"{t:g}" for b, t in PAPER_T.items() if abs(b - box) < 1), "~30")
        seeds = int(runs["seeds"][i]) if "seeds" in runs else 1
        lines.append(f"| {box:.1f} | {int(runs['N'][i])} | {seeds} | {fmt(runs['T'][i], runs['T_error'][i])} | {paper_t} | "
                     f"{fmt(runs['Z'][i], runs['Z_error'][i])} | {fmt(runs['G'][i], runs['G_error'][i])}{mark(i)} | "
                     f"{fmt(runs['G_omega'][i], runs['G_omega_error'][i])} | {fmt(*vc2[i])} | "
                     f"{hellinger[i]:.4f} | {contact[i][1]:.3f}, {contact[i][2]:.3f} |")
    lines += ["", "The distance from the elastic curve is the Hellinger distance between the measured "
              "P(v_c/sqrt(T)) and the molecular-chaos curve (0 = identical; see data-schema/results/collisions.md).", ""]
    if fits:
        lines += [f"### Fit G = a + b log2(L/L0), L0 = {l0:g} sigma", "",
                  "| runs | a (ours) | b (ours) | chi^2/dof | a (paper) | b (paper) |", "|---|---|---|---|---|---|"]
        for k, name in enumerate(fit_names):
            pa, pb = PAPER_FITS.get(name, (float("nan"), float("nan")))
            lines.append(f"| {name} | {fmt(fits['a'][k], fits['a_error'][k])} | {fmt(fits['b'][k], fits['b_error'][k])} | "
                         f"{fits['chi2_per_dof'][k]:.3g} | {pa:g} | {pb:g} |")
        lines.append("")
    # Each box's own elastic reference (its nu); files before schema 1.3 hold only nu = 0.5's.
    if not np.all(runs["G"] < runs.get("G_elastic", ELASTIC_G)):
        failed.append("G below the elastic value in every box")
    if not all(par > 0 for _, par, _ in contact):
        failed.append("velocity correlation <v1par v2par> positive at contact in every box")

    with h5py.File(results["elastic-pressure"], "r") as f:
        z, z_err, g, g_err = (f["runs"][k][0] for k in ("Z", "Z_error", "G", "G_error"))
    lines += ["## 2. Elastic hard disks at nu = 0.5", "",
              "| | ours | reference (Kolafa & Rottner 2006) | deviation |", "|---|---|---|---|",
              f"| Z = P/(nT) | {fmt(z, z_err, 6)} | {ELASTIC_Z} | {(z - ELASTIC_Z) / z_err:+.1f} sigma |",
              f"| G | {fmt(g, g_err, 6)} | {ELASTIC_G} | {(g - ELASTIC_G) / g_err:+.1f} sigma |", ""]

    lines += ["## 3. Flow field around a particle (nu = 0.5, T = 1.05)", "",
              "Ratio of the longest off-origin vector to the origin (central) vector at lag 0 "
              f"(grid bin {flow_bin:g} sigma, extent {flow_extent:g} sigma). For the Alder-Wainwright "
              "lags the longest off-origin vector of the lagged field is given relative to the "
              "lag-0 origin vector (the initial velocity), as in Alder & Wainwright.", "",
              "| bath | T | ratio (ours, lag 0) | ratio (paper) | noise floor | lagged: lag (sigma/v0, collision times): ratio |",
              "|---|---|---|---|---|---|"]
    ratios, floors = {}, {}
    for bath, paper_ratio in PAPER_FLOW_RATIOS.items():
        with h5py.File(results[f"vortex-{bath}"], "r") as f:
            lags = sorted((k for k in f["run0"].keys() if k.startswith("lag")), key=lambda k: int(k[3:]))
            tables = [f[f"run0/{k}"] for k in lags]
            origin = attr(tables[0], "origin_speed")
            ratios[bath] = (attr(tables[0], "ratio"), attr(tables[0], "ratio_error"))
            floors[bath] = noise_floor(tables[0], flow_bin, flow_extent)
            lagged = []
            for table in tables[1:]:
                x, y = table["x"][()], table["y"][()]
                speed = np.hypot(table["u_x"][()], table["u_y"][()])
                speed[(np.abs(x) < 1e-9) & (np.abs(y) < 1e-9)] = 0.0  # the origin bin
                lagged.append(f"{attr(table, 'lag_time'):g} ({attr(table, 'lag_collision_times'):.2g}): "
                              f"{np.nanmax(speed) / origin:.3g}")
        files = runs_of[f"flow-{bath}"]
        temperature = sum(steady_temperature(p) for p in files) / len(files)
        floor = f"{floors[bath]:.2g}" if math.isfinite(floors[bath]) else "-"
        lines.append(f"| {bath} | {temperature:.3g} | {fmt(*ratios[bath], 3)} | {paper_ratio} | {floor} | "
                     f"{', '.join(lagged)} |")
    lines += ["", "Noise floor: the ratio uncorrelated velocities give over the same centres and frames, "
              f"{FLOOR_100:g} / sqrt(N x frames / 100) for the default grid (docs/physics.md, \"Noise floor of the "
              "ratio\"). A ratio at the floor resolves no flow. The paper's 0.008, the same for the Boltzmann bath "
              "and for elastic disks, is this floor for about N = 900 over its 100 frames; our Boltzmann bath "
              "re-draws one particle per collision, and how many the paper's 0.008 needs is answered by "
              "workflow/config/boltzmann-sweep.yaml (summary.md: the ratio against K, the K at which it "
              "reaches 0.008)" + (", whose summary follows." if "flow-sweep-summary" in results else "."), ""]
    if "flow-sweep-summary" in results:
        lines += flow_sweep_section(results["flow-sweep-summary"], results["flow-sweep-figure"], output)
    if not ratios["white-noise"][0] > 5 * ratios["elastic"][0]:
        failed.append("white-noise flow-field ratio well above (5x) the elastic one")

    lines += structure_section(config, results)
    lines += currents_section(config, results)

    lines += figures_section(config, [path for path in results.values()
                                      if isinstance(path, str) and path.startswith("figures/")])
    lines += ["## Where our numbers differ from the paper's, and why", ""]
    box_lengths = []
    for name in config["analyses"]["pressure"]["runs"]:
        counts = [2 * collisions / n for n, collisions in map(collisions_and_particles, runs_of[name])]
        box_lengths.append(sum(counts) / len(counts))
    lines += differences(box_lengths, runs, fits, fit_names, ratios, flow_bin)
    lines += ["## Sanity checks", ""] + [f"- {'FAILED' if c in failed else 'ok'}: {c}" for c in (
        "G below the elastic value in every box",
        "velocity correlation <v1par v2par> positive at contact in every box",
        "white-noise flow-field ratio well above (5x) the elastic one")]
    lines += [""] + analysis_times_section(config) + run_times_section(inputs.runs)
    with open(output, "w") as f:
        f.write("\n".join(lines) + "\n")


write_report(snakemake.config, snakemake.input, snakemake.output[0])


