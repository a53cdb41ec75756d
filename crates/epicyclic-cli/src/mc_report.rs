//! What `epicyclic mc` reports: the JSON summary (`stages[]` with mean, std, p50, p95, p99 …),
//! the table on stdout and `report.md`.

use anyhow::Result;
use epicyclic::study::monte_carlo::{GroupShare, MonteCarlo, SobolIndex, Summary};
use serde::Serialize;
use std::fmt::Write;

/// Everything a report shows.
pub struct Report<'a> {
    /// Model label.
    pub model: String,
    /// Tolerance file.
    pub tolerances: String,
    /// The train.
    pub train: &'a epicyclic::study::monte_carlo::TrainFacts,
    /// The study.
    pub mc: &'a MonteCarlo,
    /// The summary.
    pub summary: &'a Summary,
    /// Level-0 shares of mesh (1,1).
    pub linear_shares: &'a [GroupShare],
    /// Sobol indices of the stage-1 LSC, when asked.
    pub sobol: Option<&'a [SobolIndex]>,
    /// Validity warnings on the model (e.g. a mesh stiffness far above the ISO 6336 estimate).
    pub warnings: &'a [String],
}

#[derive(Serialize)]
struct SourceRow {
    source: String,
    bound_um: f64,
    distribution: &'static str,
    origin: String,
    status: String,
}

#[derive(Serialize)]
struct Json<'a> {
    model: &'a str,
    tolerances: &'a str,
    samples: u64,
    seed: u64,
    chunk_size: usize,
    rng_layout: u32,
    stars: usize,
    mesh_stiffness_n_per_m: &'a [f64],
    stages: &'a [epicyclic::study::monte_carlo::StageSummary],
    k_gamma_tables: &'a [epicyclic::study::monte_carlo::KGammaTable],
    contact_loss_fraction: f64,
    band_fallbacks: u64,
    linear_shares_mesh_1_1: &'a [GroupShare],
    sobol_stage1: Option<&'a [SobolIndex]>,
    sources: Vec<SourceRow>,
    absorbed_sources: Vec<String>,
    gear_tolerances: &'a [(
        epicyclic::study::monte_carlo::GearKind,
        epicyclic::study::monte_carlo::iso::FlankTolerances,
    )],
    #[serde(skip_serializing_if = "Option::is_none")]
    sobol_stage1_sums: Option<[f64; 2]>,
    warnings: &'a [String],
}

/// Σ S_1 and Σ S_T over the groups.
fn sobol_sums(idx: &[SobolIndex]) -> [f64; 2] {
    [idx.iter().map(|i| i.first_order).sum(), idx.iter().map(|i| i.total).sum()]
}

impl Report<'_> {
    fn sources(&self) -> Vec<SourceRow> {
        self.mc
            .model
            .sources
            .iter()
            .map(|s| SourceRow {
                source: s.label(),
                bound_um: s.bound_m * 1e6,
                distribution: s.dist.name(),
                origin: s.origin.clone(),
                status: s.status.clone(),
            })
            .collect()
    }

    /// The JSON summary.
    pub fn to_json(&self) -> Result<String> {
        let s = &self.mc.model.settings;
        let j = Json {
            model: &self.model,
            tolerances: &self.tolerances,
            samples: self.summary.samples,
            seed: s.seed,
            chunk_size: s.chunk_size,
            rng_layout: epicyclic::study::monte_carlo::RNG_LAYOUT,
            stars: self.train.stars,
            mesh_stiffness_n_per_m: &self.train.mesh_stiffness_n_per_m,
            stages: &self.summary.stages,
            k_gamma_tables: &self.summary.k_gamma_tables,
            contact_loss_fraction: self.summary.contact_loss_fraction,
            band_fallbacks: self.summary.band_fallbacks,
            linear_shares_mesh_1_1: self.linear_shares,
            sobol_stage1: self.sobol,
            sources: self.sources(),
            absorbed_sources: self.mc.map.absorbed.iter().map(|(l, _)| l.clone()).collect(),
            gear_tolerances: &self.mc.model.gear_tables,
            sobol_stage1_sums: self.sobol.map(sobol_sums),
            warnings: self.warnings,
        };
        Ok(serde_json::to_string_pretty(&j)?)
    }

    /// The stdout table.
    pub fn table(&self) -> String {
        let mut t = String::new();
        let _ = writeln!(
            t,
            "tolerance Monte Carlo: {} with {}, {} samples, seed {}",
            self.model, self.tolerances, self.summary.samples, self.mc.model.settings.seed
        );
        let _ = writeln!(
            t,
            "\nstage  mean      std       P50       P90       P95       P99       max       worst case"
        );
        for st in &self.summary.stages {
            let _ = writeln!(
                t,
                "{:<6} {:.6}  {:.6}  {:.6}  {:.6}  {:.6}  {:.6}  {:.6}  {:.6}",
                st.stage,
                st.mean,
                st.std,
                st.p50,
                st.p90,
                st.p95,
                st.p99,
                st.max,
                st.worst_case.numerator_form
            );
        }
        t.push('\n');
        t.push_str(&self.k_gamma_section());
        t
    }

    fn k_gamma_section(&self) -> String {
        let mut t = String::new();
        let n = self.train.stars;
        let _ = writeln!(t, "K_gamma comparison for N = {n} (stage 1):");
        let st = &self.summary.stages[0];
        for k in &st.k_gamma_eq {
            let _ = writeln!(
                t,
                "  K_gamma,eq({:.2}) = {:.4}, upper bound at confidence {:.2}: {:.4}",
                k.p, k.value, k.confidence, k.upper_bound
            );
        }
        for tab in &self.summary.k_gamma_tables {
            let _ = writeln!(
                t,
                "  {}: K_gamma = {:.2}, P(LSC > K_gamma) = {:.5} [{}] -> {}",
                tab.source, tab.k_gamma, tab.exceedance[0], tab.status, tab.verdict[0]
            );
        }
        t
    }

    /// `report.md`.
    pub fn markdown(&self) -> String {
        let mut m = String::new();
        let s = &self.mc.model.settings;
        let _ = writeln!(m, "# Tolerance Monte Carlo\n");
        let _ = writeln!(
            m,
            "Model `{}`, tolerances `{}`, {} samples, seed {}, chunks of {}, RNG layout {} (Philox4x32-10). \
             Mesh stiffness {} N/m (stage {}).\n",
            self.model,
            self.tolerances,
            self.summary.samples,
            s.seed,
            s.chunk_size,
            epicyclic::study::monte_carlo::RNG_LAYOUT,
            stiffness_list(&self.train.mesh_stiffness_n_per_m),
            (1..=self.train.mesh_stiffness_n_per_m.len())
                .map(|k| k.to_string())
                .collect::<Vec<_>>()
                .join(" / ")
        );
        if !self.warnings.is_empty() {
            let _ = writeln!(m, "## Warnings\n");
            for w in self.warnings {
                let _ = writeln!(m, "- {w}");
            }
            m.push('\n');
        }
        let _ = writeln!(m, "## Load-sharing coefficient per stage\n");
        let _ = writeln!(
            m,
            "| stage | mean ± sem | std | P50 | P90 | P95 [95 % CI] | P99 [95 % CI] | max | P(LSC > {}) |",
            s.threshold
        );
        let _ = writeln!(m, "|---|---|---|---|---|---|---|---|---|");
        for st in &self.summary.stages {
            let q = |p: f64| st.quantiles.iter().find(|q| (q.p - p).abs() < 1e-12);
            let ci = |p: f64| q(p).map_or(String::new(), |q| format!(" [{:.4}, {:.4}]", q.ci_low, q.ci_high));
            let _ = writeln!(
                m,
                "| {} | {:.6} ± {:.6} | {:.6} | {:.6} | {:.6} | {:.6}{} | {:.6}{} | {:.6} | {:.5} [{:.5}, {:.5}] |",
                st.stage,
                st.mean,
                st.sem,
                st.std,
                st.p50,
                st.p90,
                st.p95,
                ci(0.95),
                st.p99,
                ci(0.99),
                st.max,
                st.exceedance.probability,
                st.exceedance.ci_low,
                st.exceedance.ci_high
            );
        }
        let _ = writeln!(m, "\nQuantiles: Hyndman–Fan type 7; intervals: distribution-free (binomial order statistics), exceedance: Clopper–Pearson.\n");
        let _ = writeln!(m, "## Worst-case stack-up\n");
        for st in &self.summary.stages {
            let _ = writeln!(
                m,
                "- stage {}: {:.6} (numerator form, the supremum for a constant stage force), {:.6} with the least stage force; sample maximum {:.6}",
                st.stage, st.worst_case.numerator_form, st.worst_case.ratio_form, st.max
            );
        }
        let _ = writeln!(m, "\n## K_γ comparison\n\n```\n{}```\n", self.k_gamma_section());
        let _ = writeln!(
            m,
            "The tabulated factors assume realistic mesh compliance and usually a floating central member; \
             Ω − 1 is nearly proportional to the series stiffness of each star's path, so read the comparison \
             with the mesh stiffness above.\n"
        );
        let _ = writeln!(m, "Minimum LSC (unloading), stage 1: mean {:.6}, median {:.6}, least {:.6}. Contact loss possible in {:.5} of samples.\n",
            self.summary.stages[0].lsc_min[0], self.summary.stages[0].lsc_min[1], self.summary.stages[0].lsc_min[2], self.summary.contact_loss_fraction);
        let _ = writeln!(
            m,
            "## Sensitivity\n\nExact linear variance shares of the force of mesh (1,1) (Level 0):\n"
        );
        let _ = writeln!(m, "| group | share |\n|---|---|");
        for g in self.linear_shares {
            let _ = writeln!(m, "| {} | {:.4} |", g.group, g.share);
        }
        if let Some(idx) = self.sobol {
            let _ = writeln!(
                m,
                "\nSobol indices of the stage-1 LSC (pick-freeze; Janon first order, Jansen total; ± bootstrap standard error and [95 % percentile interval] over {} resamples):\n",
                epicyclic::study::monte_carlo::BOOTSTRAP_REPLICATES
            );
            let _ = writeln!(m, "| group | S_T ± se [95 % CI] | S_1 ± se [95 % CI] |\n|---|---|---|");
            let mut v: Vec<&SobolIndex> = idx.iter().collect();
            v.sort_by(|a, b| b.total.total_cmp(&a.total));
            for i in v {
                let _ = writeln!(
                    m,
                    "| {} | {:.4} ± {:.4} [{:.4}, {:.4}] | {:.4} ± {:.4} [{:.4}, {:.4}] |",
                    i.group,
                    i.total,
                    i.total_se,
                    i.total_ci[0],
                    i.total_ci[1],
                    i.first_order,
                    i.first_order_se,
                    i.first_order_ci[0],
                    i.first_order_ci[1]
                );
            }
            let [s1, st] = sobol_sums(idx);
            let _ = writeln!(
                m,
                "\nΣ S_1 = {s1:.3}, Σ S_T = {st:.3}: the gap is the degree of interaction (Σ S_T = Σ S_1 = 1 for an additive output)."
            );
        }
        let _ = writeln!(
            m,
            "\n## Sources\n\n| source | bound [µm] | law | origin | status |\n|---|---|---|---|---|"
        );
        for r in self.sources() {
            let _ = writeln!(
                m,
                "| {} | {:.3} | {} | {} | {} |",
                r.source, r.bound_um, r.distribution, r.origin, r.status
            );
        }
        if !self.mc.map.absorbed.is_empty() {
            let labels: Vec<&str> = self.mc.map.absorbed.iter().map(|(l, _)| l.as_str()).collect();
            let _ = writeln!(
                m,
                "\nAbsorbed (equal on every mesh of their stage, no influence): {}.",
                labels.join(", ")
            );
        }
        m
    }
}

/// The stiffnesses as `2.000e10 / 1.000e10` [N/m].
fn stiffness_list(k: &[f64]) -> String {
    k.iter().map(|k| format!("{k:.3e}")).collect::<Vec<_>>().join(" / ")
}
