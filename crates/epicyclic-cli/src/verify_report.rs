//! Text of `epicyclic verify`: the side-by-side tables (Markdown, readable on a terminal too) and
//! the verification report (`--report`, committed as docs/verification.md). Nothing here depends
//! on wall-clock time or paths, so the report is reproducible.

use super::cases::{Comparison, DynamicCase, Side, FINE_DT_S};
use std::fmt::Write;

fn kn(x: f64) -> String {
    format!("{:.3}", x / 1e3)
}

fn min_of(v: &[f64]) -> f64 {
    v.iter().copied().fold(f64::INFINITY, f64::min)
}

/// The side-by-side table of one comparison, with its differences, expectation and verdict.
pub fn comparison(out: &mut String, c: &Comparison, refined: bool) {
    let (l, k) = (&c.lumped, &c.contact);
    let (t0, t1) = l.sharing.window_s;
    let _ = writeln!(out, "### {}\n", c.title);
    let _ = writeln!(out, "- lumped: {}\n- contact: {}", l.label, k.label);
    let refine =
        if refined { format!("; extremes refined on a {FINE_DT_S:e} s grid") } else { String::new() };
    let _ = writeln!(out, "- window {t0:.4}–{t1:.4} s, {} samples{refine}\n", l.times.len());
    let _ = writeln!(out, "| stage | star | max LSC lumped | max LSC contact | min LSC lumped | min LSC contact | mean F lumped [kN] | mean F contact [kN] | max F lumped [kN] | max F contact [kN] |");
    let _ = writeln!(out, "|---|---|---|---|---|---|---|---|---|---|");
    for (a, b) in l.sharing.stages.iter().zip(&k.sharing.stages) {
        let _ = writeln!(
            out,
            "| {} | all | **{:.6}** | **{:.6}** | {:.6} | {:.6} | | | | |",
            a.name,
            a.lsc,
            b.lsc,
            min_of(&a.star_min),
            min_of(&b.star_min)
        );
        for i in 0..a.star_max.len() {
            let _ = writeln!(
                out,
                "| | {} | {:.6} | {:.6} | {:.6} | {:.6} | {} | {} | {} | {} |",
                i + 1,
                a.star_max[i],
                b.star_max[i],
                a.star_min[i],
                b.star_min[i],
                kn(a.mean_force_n[i]),
                kn(b.mean_force_n[i]),
                kn(a.max_force_n[i]),
                kn(b.max_force_n[i])
            );
        }
    }
    differences(out, c);
}

fn differences(out: &mut String, c: &Comparison) {
    let per_stage: Vec<String> = c
        .lumped
        .sharing
        .stages
        .iter()
        .zip(&c.contact.sharing.stages)
        .map(|(a, b)| format!("{:+.2e}", b.lsc - a.lsc))
        .collect();
    let coast = if c.max_coast_force_n > 0.0 {
        format!("coast flanks touched (largest coast force {} kN)", kn(c.max_coast_force_n))
    } else {
        "the coast flanks never touched".to_string()
    };
    let e = &c.expected;
    let verdict =
        if c.agrees() { "agrees within the stated tolerance" } else { "DIFFERS beyond the stated tolerance" };
    let _ = writeln!(
        out,
        "\n- stage LSC difference contact − lumped: {} (stage 1, stage 2); largest pointwise difference \
         |ΔΩ| = {:.2e}, |ΔF|/F̄ = {:.2e}; {coast}",
        per_stage.join(", "),
        c.max_lsc_difference,
        c.max_force_difference
    );
    let _ = writeln!(
        out,
        "- expected ({}): stage LSCs within {:.1e}, pointwise within {:.1e}; cause: {}",
        e.source, e.lsc_tolerance, e.pointwise_tolerance, e.cause
    );
    for note in &c.notes {
        let _ = writeln!(out, "- {note}");
    }
    let _ = writeln!(out, "- verdict: **{verdict}**\n");
}

/// Peak-to-peak of the stage-1 drive forces over the window relative to their mean, and the
/// range [min, max] [N].
fn fluctuation(side: &Side) -> (f64, f64, f64) {
    let n = side.sharing.stages[0].mean_force_n.len();
    let f = side.forces.iter().flat_map(|r| r[..n].iter().copied());
    let (lo, hi) = f.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(x), b.max(x)));
    let mean = side.sharing.stages[0].mean_force_n.iter().sum::<f64>() / n as f64;
    ((hi - lo) / mean, lo, hi)
}

/// CONTACT.md §9.3's computed values: (case, F₁ range [kN], p-p/mean, stage LSCs, min Ω).
const PROTOTYPE: [(&str, &str, &str, &str, &str); 2] = [
    ("asymmetric 30°/20°", "430.6–463.8", "7.4 %", "1.0325 / 1.0326", "0.959"),
    ("symmetric 20°/20°", "406.7–422.5", "3.8 %", "1.0210 / 1.0212", "0.983"),
];

/// The §9.3 table of the dynamic cases next to the prototype's values.
pub fn adams_table(out: &mut String, cases: &[DynamicCase]) {
    let _ = writeln!(out, "| case | model | F₁ range [kN] | F₁ p-p / mean | stage LSC 1 / 2 | min Ω | settled (≥ 95 % F̄) | first-20-ms peak / later peak |");
    let _ = writeln!(out, "|---|---|---|---|---|---|---|---|");
    for case in cases {
        for (name, side) in [("contact", &case.comparison.contact), ("lumped", &case.comparison.lumped)] {
            let (pp, lo, hi) = fluctuation(side);
            let s = &side.sharing.stages;
            let minimum = min_of(&s[0].star_min).min(min_of(&s[1].star_min));
            let (settled, peak) = if name == "contact" {
                (format!("{:.1} ms", case.settled_s * 1e3), format!("{:.4}", case.overshoot_ratio))
            } else {
                (String::new(), String::new())
            };
            let _ = writeln!(
                out,
                "| {} | {name} | {:.1}–{:.1} | {:.1} % | {:.4} / {:.4} | {:.3} | {settled} | {peak} |",
                case.label,
                lo / 1e3,
                hi / 1e3,
                100.0 * pp,
                s[0].lsc,
                s[1].lsc,
                minimum
            );
        }
        if let Some(p) = PROTOTYPE.iter().find(|p| p.0 == case.label) {
            let _ = writeln!(
                out,
                "| {} | CONTACT.md prototype | {} | {} | {} | {} | 8.9–9.6 ms | |",
                p.0, p.1, p.2, p.3, p.4
            );
        }
    }
    let _ = writeln!(out);
}

/// The paper's §VII claims against the dynamic cases (asymmetric first, symmetric second).
pub fn claims(out: &mut String, asym: &DynamicCase, sym: &DynamicCase) {
    let (pa, ps) = (fluctuation(&asym.comparison.contact).0, fluctuation(&sym.comparison.contact).0);
    let excess = |c: &DynamicCase| c.comparison.contact.sharing.stages[0].lsc - 1.0;
    let (ea, es) = (excess(asym), excess(sym));
    let stage_gap = |c: &DynamicCase| {
        let s = &c.comparison.contact.sharing.stages;
        (s[0].lsc - s[1].lsc).abs()
    };
    let settled = asym.settled_s <= 0.0105 && sym.settled_s <= 0.0105;
    let no_overshoot = asym.overshoot_ratio <= 1.005 && sym.overshoot_ratio <= 1.005;
    let verdict = |ok: bool| if ok { "**reproduced**" } else { "**not reproduced**" };
    let _ = writeln!(out, "| the paper says (§VII, Figs 26–29) | this model | verdict |\n|---|---|---|");
    let _ = writeln!(
        out,
        "| the mesh forces rise from zero and reach their working level within the 0.01 s ramp | every mesh stays ≥ 95 % of F̄ from {:.1} ms (asymmetric) and {:.1} ms (symmetric); the largest force of the first 20 ms is {:.4} / {:.4} of the largest later (no overshoot: the IMPACT damping is over-critical) | {} |",
        asym.settled_s * 1e3, sym.settled_s * 1e3, asym.overshoot_ratio, sym.overshoot_ratio, verdict(settled && no_overshoot)
    );
    let _ = writeln!(
        out,
        "| the LSC varies periodically | with perfect geometry the LSC ripples at the mesh frequencies (45.3 and 90.7 Hz), from the phase-shifted contact-line ripple of the three stars: stage LSC {:.4} (asymmetric), {:.4} (symmetric) | {} |",
        1.0 + ea, 1.0 + es, verdict(ea > 0.0 && es > 0.0)
    );
    let _ = writeln!(
        out,
        "| the asymmetric system's mesh-force fluctuation is smaller than the symmetric one's | F₁ p-p / mean {:.1} % (asymmetric) against {:.1} % (symmetric), {:.1}× | {} — as CONTACT.md §9.3 expects: the 30° drive flank has the smaller transverse contact ratio (1.39 / 1.36 against 1.83 / 1.71), so its contact-line length ripples more (8.4 % / 8.6 % p-p against 5.3 % / 6.8 %) |",
        100.0 * pa, 100.0 * ps, pa / ps, verdict(pa < ps)
    );
    let _ = writeln!(
        out,
        "| the asymmetric LSC curve has the smaller amplitude | LSC excess Ω − 1: {:.4} (asymmetric) against {:.4} (symmetric), {:.1}× | {} — same cause; the paper's observation may stem from ADAMS' tessellated-contact noise or unreported differences between its two CAD models |",
        ea, es, ea / es, verdict(ea < es)
    );
    let _ = writeln!(
        out,
        "| the two stages have different LSCs | stage 1 and stage 2 LSCs agree within {:.1e} (asymmetric) and {:.1e} (symmetric): the stars turn freely, so their torque balance ties the stages | **not reproduced** (by design of the physical model, MODEL.md §0) |\n",
        stage_gap(asym), stage_gap(sym)
    );
}
