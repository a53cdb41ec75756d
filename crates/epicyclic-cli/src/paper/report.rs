//! REPORT.md: for each study the paper's number or stated trend, our result in `SunAnchored` and
//! `PaperCompat`, and a verdict computed from our data (reproduced / not reproduced) with the
//! physical reason from MODEL.md §12. No timings, so the text is a pure function of the model.

use super::{series, Histories, Point, Solver, Study, MODES};
use std::fmt::Write;

/// Stage-LSC curves of one study variant: `[mode][stage]` → values in x order (NaN if failed).
fn curves(points: &[Point], s: usize, v: usize) -> [[Vec<f64>; 2]; 2] {
    let get = |m: usize, k: usize| -> Vec<f64> {
        series(points, s, v, m).iter().map(|p| p.lsc.as_ref().map_or(f64::NAN, |l| l[k])).collect()
    };
    [[get(0, 0), get(0, 1)], [get(1, 0), get(1, 1)]]
}

fn span(v: &[f64]) -> (f64, f64) {
    v.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)))
}

fn increasing(v: &[f64]) -> bool {
    v.windows(2).all(|w| w[1] >= w[0] - 1e-12)
}

fn decreasing(v: &[f64]) -> bool {
    v.windows(2).all(|w| w[1] <= w[0] + 1e-12)
}

fn verdict(ok: bool) -> &'static str {
    if ok {
        "**reproduced**"
    } else {
        "**not reproduced**"
    }
}

fn fmt_x(study: &Study, x: f64) -> String {
    match study.x_unit {
        "N/m" | "N·s/m" | "N·m" => format!("{x:.3e}"),
        "rad" => format!("{x:.4}"),
        _ => format!("{x}"),
    }
}

fn table(out: &mut String, study: &Study, points: &[Point], s: usize) {
    let paper_col = study.paper_values.is_some();
    for (v, variant) in study.variants.iter().enumerate() {
        let c = curves(points, s, v);
        let _ = writeln!(out, "\n*{}*\n", variant.name);
        let mut header = format!(
            "| {} [{}] | SunAnchored Ω₁ | SunAnchored Ω₂ | PaperCompat Ω₁ | PaperCompat Ω₂ |",
            study.x_label, study.x_unit
        );
        let mut rule = String::from("|---|---|---|---|---|");
        if paper_col {
            header.push_str(" paper |");
            rule.push_str("---|");
        }
        let _ = writeln!(out, "{header}\n{rule}");
        for (i, &x) in study.x.iter().enumerate() {
            let mut row = format!(
                "| {} | {:.6} | {:.6} | {:.6} | {:.6} |",
                fmt_x(study, x),
                c[0][0][i],
                c[0][1][i],
                c[1][0][i],
                c[1][1][i]
            );
            if let Some(paper) = &study.paper_values {
                let val = paper.iter().find(|p| !p.is_empty()).map_or(f64::NAN, |p| p[i]);
                let _ = write!(row, " {val:.4} |");
            }
            let _ = writeln!(out, "{row}");
        }
        let failed: Vec<&Point> = series(points, s, v, 0)
            .into_iter()
            .chain(series(points, s, v, 1))
            .filter(|p| p.lsc.is_err())
            .collect();
        for p in failed {
            let _ = writeln!(
                out,
                "\nfailed point ({:?}, x = {}): {}",
                MODES[p.mode],
                study.x[p.x],
                p.lsc.as_ref().err().map_or("", |e| e)
            );
        }
    }
}

/// Rise of the SunAnchored stage-1 LSC from the default 6 µm to the end of the range, per body.
fn rises(study: &Study, points: &[Point], s: usize) -> Vec<(String, f64, bool)> {
    let from = study.x.iter().position(|&x| x >= 6.0).unwrap_or(0);
    study
        .variants
        .iter()
        .enumerate()
        .map(|(v, var)| {
            let cur = &curves(points, s, v)[0][0][from..];
            (var.name.clone(), cur[cur.len() - 1] - cur[0], increasing(cur))
        })
        .collect()
}

fn error_verdicts(study: &Study, points: &[Point], s: usize) -> Vec<String> {
    let rise = rises(study, points, s);
    let list = rise.iter().map(|(n, d, _)| format!("{n} {d:+.4}")).collect::<Vec<_>>().join(", ");
    let mut v = vec![
        format!(
            "LSC grows with every gear's error beyond the default 6 µm: {} (SunAnchored rise from 6 to 30 µm: {list}). Below 6 µm a curve can fall first: the varied error then partly offsets the other bodies' default errors, which peak at the same star.",
            verdict(rise.iter().all(|r| r.2))
        ),
    ];
    if study.id.starts_with("fig20") {
        let external = rise[0].1.max(rise[2].1);
        let internal = rise[1].1.max(rise[3].1);
        v.push(format!(
            "External-mesh gears (sun, large stars) matter more: {} (largest rise external {external:.4}, internal {internal:.4}). Here the internal-mesh errors weigh more; one contributing fact is that the stage-1 mesh is twice as stiff (2e10 against 1e10 N/m), so the same error is a larger force there.",
            verdict(external > internal)
        ));
    } else {
        let manufacturing = rises_of("fig20_manufacturing_error", points);
        if let Some(m) = manufacturing {
            let less = rise.iter().zip(&m).all(|(a, b)| a.1 < b.1);
            v.push(format!(
                "Installation errors weigh less than manufacturing errors: {} (rise 6→30 µm, installation against eccentricity, per body: {}).",
                verdict(less),
                rise.iter().zip(&m).map(|(a, b)| format!("{} {:.4}/{:.4}", a.0, a.1, b.1)).collect::<Vec<_>>().join(", ")
            ));
        }
        v.push("With the Table 2 values the installation errors of the ring and small stars, and of the sun and large stars, cancel exactly (MODEL.md §5.3); varying one body's error breaks that cancellation.".to_string());
    }
    v
}

fn rises_of(id: &str, points: &[Point]) -> Option<Vec<(String, f64, bool)>> {
    let studies = super::studies::studies();
    let s = studies.iter().position(|st| st.id == id)?;
    Some(rises(&studies[s], points, s))
}

fn verdicts(study: &Study, points: &[Point], s: usize) -> Vec<String> {
    let c = |v: usize| curves(points, s, v);
    match study.id {
        "table3_pressure_angle_stage1" | "table4_pressure_angle_stage2" => {
            let k = if study.id.starts_with("table3") { 0 } else { 1 };
            let ours = &c(0)[0][k];
            let (lo, hi) = span(ours);
            let paper = study.paper_values.as_ref().map(|p| span(&p[k])).unwrap_or((f64::NAN, f64::NAN));
            let (plo, phi) = span(&c(0)[1][k]);
            vec![
                format!(
                    "Magnitude {}: SunAnchored gives {lo:.4}–{hi:.4}, the paper {:.4}–{:.4}; PaperCompat {plo:.4}–{phi:.4}. The paper's level needs its torsional springs on every body (MODEL.md §13 D10); the physical model has equal stage LSCs.",
                    verdict(lo <= paper.1 && hi >= paper.0),
                    paper.0,
                    paper.1
                ),
                format!(
                    "\"Small effect\" {}: the LSC changes by {:.4} over 20–34°, {} (the paper: scattered, \"no certain rule\"); the angle acts through the line-of-action direction, r_b and β_b only.",
                    verdict(hi - lo < 0.1),
                    hi - lo,
                    if decreasing(ours) { "decreasing smoothly and monotonically" } else { "not monotonically" }
                ),
            ]
        }
        "fig20_manufacturing_error" | "fig21_installation_error" => error_verdicts(study, points, s),
        "fig22_support_stiffness" => {
            let expected = [1.0, -1.0, -1.0, -1.0];
            study
                .variants
                .iter()
                .enumerate()
                .map(|(v, var)| {
                    let cur = &c(v)[0][0];
                    let d = cur[cur.len() - 1] - cur[0];
                    let ok = d.signum() == expected[v];
                    format!(
                        "{}: SunAnchored change {d:+.4} from 2e10 to 1e11 N/m; paper: {} — {}{}",
                        var.name,
                        if expected[v] > 0.0 { "rises" } else { "falls" },
                        verdict(ok),
                        if ok { "." } else { ". A stiffer support lets a body follow its own error less, so its error loads the meshes more (MODEL.md §12)." }
                    )
                })
                .collect()
        }
        "fig23_mesh_damping" => (0..2)
            .map(|v| {
                let cur = &c(v)[0][v];
                let (lo, hi) = span(cur);
                format!(
                    "{}: stage-{} LSC changes by {:.1e} over 0.5e6–2.5e6 N·s/m (paper: +{}) — {}: the response is quasi-static (excitation ≤ 2.3 Hz, lowest mode ≈ 1.6 kHz), so damping hardly matters (MODEL.md §12).",
                    study.variants[v].name,
                    v + 1,
                    hi - lo,
                    if v == 0 { "0.2" } else { "0.06" },
                    verdict(hi - lo > 0.01)
                )
            })
            .collect(),
        "fig24_installation_phase" => {
            let central = &c(0)[0][0];
            let stars = &c(1)[0][0];
            let argmax = central.iter().enumerate().fold(0, |b, (i, &v)| if v > central[b] { i } else { b });
            let peak = study.x[argmax];
            vec![
                format!(
                    "Central gears: maximum at {peak:.3} rad ({:.0}°) (paper: about 30°, rise then fall) — {}.",
                    peak.to_degrees(),
                    verdict(argmax > 0 && argmax + 1 < central.len())
                ),
                format!("Star gears: LSC {} with the phase (paper: rises) — {}.", if increasing(stars) { "rises" } else { "does not rise monotonically" }, verdict(increasing(stars))),
                "Moving the phase of one body's installation error away from its partner's breaks the exact cancellation of the default errors (MODEL.md §5.3).".to_string(),
            ]
        }
        "fig25_input_torque" => {
            let asym = &c(0)[0][0];
            let sym = &c(1)[0][0];
            let lower = asym.iter().zip(sym).all(|(a, s)| a < s);
            let scaling = asym.iter().zip(&study.x).map(|(o, t)| (o - 1.0) * t).collect::<Vec<_>>();
            let (slo, shi) = span(&scaling);
            vec![
                format!("LSC falls as the torque grows: {} ((Ω − 1)·T_in = {slo:.1}–{shi:.1} N·m, constant: the error forces do not depend on the load, MODEL.md O13).", verdict(decreasing(asym) && decreasing(sym))),
                format!(
                    "Asymmetric below symmetric at every torque: {} (at 3e5 N·m: asymmetric {:.4}, symmetric {:.4}). The larger drive pressure angle gives a smaller base radius and a steeper line of action, which changes how each error projects on the mesh.",
                    verdict(lower),
                    asym[2],
                    sym[2]
                ),
            ]
        }
        "floating_members" => study
            .variants
            .iter()
            .enumerate()
            .map(|(v, var)| {
                let cur = &c(v)[0][0];
                let supported = cur[2].min(cur[3]);
                if cur[0].is_finite() {
                    format!(
                        "{}: SunAnchored LSC {:.6} floating against {:.4}/{:.4} with 1e13/2e13 N/m radial supports — lower when floating: {}. For equally spaced stars every vector error reaches the meshes as a first harmonic of the star index, which the free translation of a floating member takes up (MODEL.md O11 generalised), and equal constant errors are absorbed by rotation.",
                        var.name,
                        cur[0],
                        cur[2],
                        cur[3],
                        verdict(cur[0] < supported)
                    )
                } else {
                    format!(
                        "{}: not computable at zero radial stiffness — the stiffness matrix is singular: with the stars on fixed pins, ring and sun can translate together while the stars turn, deforming no mesh (a mechanism). With a soft 1e8 N/m radial support the LSC is {:.6} against {:.4} supported: lower {}.",
                        var.name,
                        cur[1],
                        cur[2],
                        verdict(cur[1] < supported)
                    )
                }
            })
            .collect(),
        "input_speed" => {
            let cur = &c(0)[0][0];
            let (lo, hi) = span(cur);
            let argmax = cur.iter().enumerate().fold(0, |b, (i, &v)| if v > cur[b] { i } else { b });
            vec![
                format!(
                    "Over {}–{} r/min the SunAnchored stage-1 LSC stays within {lo:.4}–{hi:.4} (spread {:.1e}, largest at {} r/min). The level itself, about 0.016 above the constant-stiffness 1.2649, is the effect of the time-varying stiffness (CONTACT.md §0 quotes 1.282791 quasi-statically).",
                    study.x[0],
                    study.x[study.x.len() - 1],
                    hi - lo,
                    study.x[argmax]
                ),
                "The mesh-frequency harmonics cross the lowest modes in this range (`epicyclic modes`: mode 1 at 1594 Hz meets mesh 2 at 3×, 2×, 1× near 100, 150, 300 r/min) but give no visible peak: mode 1 is mainly output-shaft torsion, and the mesh-dominated modes are over-damped by the default mesh damping of 1e6 N·s/m (ζ ≈ 1–3.8). No number in the paper to compare with.".to_string(),
            ]
        }
        _ => Vec::new(),
    }
}

/// The whole report.
pub fn render(studies: &[Study], points: &[Point], histories: &Histories) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "# Reproduction of Mo et al., two-stage asymmetric star gear train\n");
    let _ = writeln!(
        out,
        "Generated by `epicyclic paper` from the model of MODEL.md (`paper` preset = Table 2). Every study is run in the physical default `SunAnchored` mode and in `PaperCompat`, which reproduces the paper's double-anchored equations. Ω₁ and Ω₂ are the stage load-sharing coefficients (max over stars and one common period, MODEL.md §9). Verdicts are computed from the data below. Points are solved by the exact periodic steady state unless the section says otherwise.\n"
    );
    let _ = writeln!(out, "## Default model (Figs 16–19)\n");
    let _ = writeln!(out, "| mode | Ω₁ | Ω₂ | mean F₁ [N] | mean F₂ [N] |\n|---|---|---|---|---|");
    for (mode, run) in MODES.iter().zip(&histories.runs) {
        let s = &run.sharing.stages;
        let mean = |k: usize| s[k].mean_force_n.iter().sum::<f64>() / s[k].mean_force_n.len() as f64;
        let _ = writeln!(
            out,
            "| {mode:?} | {:.6} | {:.6} | {:.1} | {:.1} |",
            s[0].lsc,
            s[1].lsc,
            mean(0),
            mean(1)
        );
    }
    let _ = writeln!(out, "| paper (Figs 16, 17) | 1.3685 | 1.5565 | – | – |\n");
    let sa = &histories.runs[0].sharing.stages;
    let _ = writeln!(
        out,
        "- Equal stage LSCs in `SunAnchored` ({:.6} and {:.6}): the stars turn freely on their pins, so each compound star's torque balance ties its two mesh forces together (MODEL.md §0). The paper's unequal 1.3685/1.5565 are **not reproduced**; `PaperCompat` gives unequal values close to the paper's stage 2 and far from its stage 1. Time histories: `plots/default_SunAnchored/`, `plots/default_PaperCompat/`.\n",
        sa[0].lsc, sa[1].lsc
    );
    for (s, study) in studies.iter().enumerate() {
        let _ = writeln!(out, "## {} ({})\n", study.title, study.source);
        let _ = writeln!(out, "Paper: {}.\n", study.paper);
        if study.solver == Solver::HhtContactLine {
            let _ = writeln!(out, "Method: HHT-α time integration with the contact-line mesh stiffness of MODEL.md §6.4 at every point (the exact periodic solution needs constant stiffness); Δt = 1/(40 f_m2), MODEL.md §8.3's bound for time-varying stiffness (longer than the 1e-4 s default below 47 r/min; the check below compares it with the exact solution); window one common period after 0.1 s.\n");
        }
        if study.solver == Solver::HhtContactLine {
            let (rpm, exact, hht) = histories.speed_check;
            let _ = writeln!(out, "Step check: at {rpm} r/min with constant stiffness, HHT with this Δt gives Ω₁ = {hht:.6} against the exact {exact:.6} (difference {:.1e}).\n", hht - exact);
        }
        for line in verdicts(study, points, s) {
            let _ = writeln!(out, "- {line}");
        }
        table(&mut out, study, points, s);
        let _ = writeln!(out, "\nData: `data/{}.csv`; plots: `plots/{}_*.png`.\n", study.id, study.id);
    }
    out
}
