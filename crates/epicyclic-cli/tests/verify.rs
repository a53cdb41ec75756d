//! End-to-end tests of `epicyclic verify`: the lumped model against the tooth-contact model.

mod common;
use common::{epicyclic, stderr, stdout};

fn temp_dir(name: &str) -> tempfile::TempDir {
    common::scratch_dir(&format!("epicyclic-verify-{name}-"))
}

/// The bold stage-LSC pair (lumped, contact) of every `| stage … | all |` row of a section.
fn stage_lscs(section: &str) -> Vec<(f64, f64)> {
    section
        .lines()
        .filter(|l| l.starts_with("| stage") && l.contains("| all |"))
        .map(|l| {
            let cells: Vec<f64> =
                l.split('|').filter_map(|c| c.trim().trim_matches('*').parse().ok()).collect();
            (cells[0], cells[1])
        })
        .collect()
}

fn section<'a>(text: &'a str, title: &str) -> &'a str {
    let start = text.find(title).unwrap_or_else(|| panic!("no section `{title}` in\n{text}"));
    let rest = &text[start..];
    let end = rest[4..].find("\n### ").map_or(rest.len(), |e| e + 4);
    &rest[..end]
}

// The default model reports CONTACT.md's CO9a (constant stiffness: the lumped exact 1.264924 and
// the contact model within 4e-4, pointwise 5.1e-4 in the same regime) and CO9b (time-varying
// stiffness: the lumped contact-line model in phase and the contact model within 4e-4, pointwise
// 3e-3, and the +1.4 % over the lumped default) with verdicts within the stated tolerances.
#[test]
fn default_verify_reports_constant_and_time_varying_stiffness_agreement() {
    let o = epicyclic(&["verify"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    let co9a = section(&text, "### constant mesh stiffness (CO9a)");
    let co9b = section(&text, "### time-varying mesh stiffness from the geometry (CO9b)");
    for (lumped, contact) in stage_lscs(co9a) {
        assert!(
            (lumped - 1.264924).abs() < 1e-6 && (contact - lumped).abs() < 4e-4,
            "CO9a {lumped} {contact}"
        );
    }
    for (lumped, contact) in stage_lscs(co9b) {
        assert!(
            (lumped - 1.282791).abs() < 2e-5 && (contact - lumped).abs() < 4e-4,
            "CO9b {lumped} {contact}"
        );
    }
    for s in [co9a, co9b] {
        assert!(s.contains("verdict: **agrees within the stated tolerance**"), "{s}");
        assert!(s.contains("expected (CONTACT.md CO9") && s.contains("cause:"), "{s}");
        assert!(s.contains("largest pointwise difference") && s.contains("mean F lumped [kN]"), "{s}");
    }
    assert!(co9b.contains("+1.40 %"), "{co9b}");
}

#[test]
fn verify_json_carries_both_comparisons() {
    let o = epicyclic(&["verify", "--format", "json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_str(&stdout(&o)).expect("valid JSON");
    let steady = v["steady"].as_array().expect("steady comparisons");
    assert_eq!(steady.len(), 2);
    for c in steady {
        let lsc = c["contact"]["sharing"]["stages"][0]["lsc"].as_f64().expect("lsc");
        assert!(lsc > 1.26 && lsc < 1.29, "{lsc}");
        assert!(c["max_lsc_difference"].as_f64().expect("difference") < 3e-3);
    }
}

// `--preset adams-paper` runs CONTACT.md §9 for asymmetric and symmetric teeth and writes the
// analogues of the paper's Figs 26–29; the contact model reproduces the prototype's §9.3 values
// (F₁ 430.6–463.8 kN, 7.4 % p-p; symmetric 406.7–422.5 kN, 3.8 %).
#[test]
fn adams_paper_verify_writes_the_figure_analogues() {
    let tmp = temp_dir("adams");
    let dir = tmp.path();
    let o = epicyclic(&["verify", "--preset", "adams-paper", "--out", dir.to_str().expect("path"), "--plot"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    assert!(text.contains("| asymmetric 30°/20° | contact | 430.6–463.8 | 7.4 % |"), "{text}");
    assert!(text.contains("| symmetric 20°/20° | contact | 406.7–422.5 | 3.8 % |"), "{text}");
    assert_eq!(text.matches("verdict: **agrees within the stated tolerance**").count(), 2, "{text}");
    for stem in [
        "fig26_stage1_mesh_forces",
        "fig27_stage2_mesh_forces",
        "fig28_lsc_symmetric",
        "fig29_lsc_asymmetric",
    ] {
        for ext in ["png", "svg"] {
            let p = dir.join(format!("{stem}.{ext}"));
            assert!(
                p.metadata().map(|m| m.len() > 1000).unwrap_or(false),
                "{} missing or empty",
                p.display()
            );
        }
    }
    assert!(dir.join("verify.json").exists() && dir.join("verify.md").exists());
}

#[test]
fn committed_verification_report_is_up_to_date() {
    let tmp = temp_dir("report");
    let dir = tmp.path();
    std::fs::create_dir_all(dir).expect("temp dir");
    let path = dir.join("verification.md");
    let o = epicyclic(&["verify", "--report", path.to_str().expect("path")]);
    assert!(o.status.success(), "{}", stderr(&o));
    let fresh = std::fs::read_to_string(&path).expect("report written");
    let committed_path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/verification.md");
    let committed = std::fs::read_to_string(committed_path).expect("docs/verification.md exists");
    assert!(
        fresh == committed,
        "docs/verification.md is stale: regenerate it with `epicyclic verify --report docs/verification.md`"
    );
    assert!(fresh.contains("**not reproduced** — as CONTACT.md §9.3 expects"), "{fresh}");
}

#[test]
fn report_with_a_model_is_bad_input() {
    let o = epicyclic(&["verify", "--report", "x.md", "--preset", "paper"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("--report") && !stderr(&o).contains("panicked"), "{}", stderr(&o));
}

#[test]
fn bad_contact_settings_exit_with_code_2_naming_the_field() {
    let o = epicyclic(&["verify", "--set", "contact.slices=0"]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("contact.slices"), "{}", stderr(&o));
}
