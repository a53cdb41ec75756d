//! A structured, seeded generator of model inputs for fuzzing (stable Rust, no fuzzing engine):
//! valid models with one to three fields mutated to extremes or wrong types, unknown keys,
//! Unicode, huge arrays, truncated TOML and random bytes. Shared by the library's pipeline fuzz
//! test and the CLI's subcommand fuzz test.
#![allow(dead_code)]

use epicyclic::model::{preset, topology_preset};

/// SplitMix64: a tiny, well-mixed deterministic generator (Steele, Lea & Flood 2014).
pub struct Rng(u64);

impl Rng {
    /// A generator from a seed.
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A uniform index below `n` (n > 0).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }

    /// One element of a non-empty slice.
    pub fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

/// One generated input: a model file text, or `--set` assignments on a preset.
#[derive(Debug, Clone)]
pub enum Input {
    /// A whole model file.
    Text(String),
    /// A preset and `PATH=VALUE` overrides.
    Sets { preset: &'static str, sets: Vec<String> },
    /// A whole planetary model file (the topology form, `[[member]]` tables).
    TopologyText(String),
    /// A planetary preset and `PATH=VALUE` overrides.
    TopologySets { preset: &'static str, sets: Vec<String> },
}

/// Every leaf path of the resolved paper model (`stage1.face_width_mm`, `errors.ring.runout_um`…),
/// with its TOML value as text.
pub fn leaf_paths() -> Vec<(String, String)> {
    let spec = preset("paper").and_then(|s| s.resolved()).expect("paper resolves");
    let text = spec.to_toml_string().expect("toml");
    let table: toml::Table = toml::from_str(&text).expect("reparse");
    let mut out = Vec::new();
    walk("", &toml::Value::Table(table), &mut out);
    out
}

/// Every leaf path of the demo planetary model (`member[0].mass_kg`,
/// `planet_set[0].steps[0].meshes[1].stiffness_n_per_m`…), with its TOML value as text.
pub fn topology_leaf_paths() -> Vec<(String, String)> {
    let table: toml::Table = toml::from_str(&topology_base()).expect("reparse");
    let mut out = Vec::new();
    walk("", &toml::Value::Table(table), &mut out);
    out
}

/// The demo planetary model as TOML.
fn topology_base() -> String {
    topology_preset("demo-30-30-90").expect("preset").and_then(|s| s.to_toml_string()).expect("toml")
}

fn walk(prefix: &str, v: &toml::Value, out: &mut Vec<(String, String)>) {
    match v {
        toml::Value::Table(t) => {
            for (k, v) in t {
                let p = if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") };
                walk(&p, v, out);
            }
        }
        // arrays of tables ([[member]]) are walked element by element, `name[i]`
        toml::Value::Array(a) if a.first().is_some_and(|v| v.is_table()) => {
            for (i, v) in a.iter().enumerate() {
                walk(&format!("{prefix}[{i}]"), v, out);
            }
        }
        other => out.push((prefix.to_string(), other.to_string())),
    }
}

const PRESETS: [&str; 5] = ["paper", "symmetric20", "paper-compat", "adams-verification", "adams-paper"];

/// The planetary presets the topology inputs start from.
pub const TOPOLOGY_PRESETS: [&str; 2] = ["lin-parker-1999", "demo-30-30-90"];

/// Which model form a generator mutates: its list-valued fields and its count field.
struct Form {
    lists: &'static [&'static str],
    count: &'static str,
}

const STAR_FORM: Form = Form {
    lists: &["star_angles_deg", "errors.small_star.eccentricity_um", "stage1.extra_error_um"],
    count: "stars",
};

const TOPOLOGY_FORM: Form = Form {
    lists: &[
        "planet_set[0].angles_deg",
        "planet_set[0].pin_errors_um",
        "planet_set[0].planet_errors",
        "member",
    ],
    count: "planet_set[0].count",
};

/// Extreme and ill-typed values, as TOML text.
const VALUES: &[&str] = &[
    "0",
    "-0.0",
    "-1",
    "1e-300",
    "-1e-300",
    "1e300",
    "-1e300",
    "nan",
    "inf",
    "-inf",
    "9223372036854775807",
    "-9223372036854775808",
    "4294967296",
    "2.5",
    "1",
    "2",
    "64",
    "65",
    "\"text\"",
    "\"ßµ°🙂\"",
    "true",
    "[]",
    "[1, 2]",
    "[1, \"a\"]",
    "{ a = 1 }",
    "{ kind = \"Backlash\", backlash_um = -5 }",
    "{ kind = \"Impact\", stiffness = 1e10, exponent = 1.5, max_damping_ns_per_m = 1e6, full_damping_depth_mm = 0.1 }",
    "{ kind = \"ContactLoss\" }",
    "{ kind = \"Nope\" }",
    "1979-05-27",
    "RingAnchored",
    "PaperCompat",
    "Bogus",
    "[[1]]",
    "'",
    "\"",
    "",
];

/// A mutated version of the numeric value `v`.
fn scaled(rng: &mut Rng, v: &str) -> String {
    let x: f64 = v.parse().unwrap_or(1.0);
    let factor = *rng.pick(&[-1.0, 0.0, 1e-12, 1e-6, 0.5, 0.999, 1.001, 2.0, 1e6, 1e12, 1e30]);
    format!("{:e}", x * factor)
}

fn huge_array(rng: &mut Rng) -> String {
    let len = *rng.pick(&[0usize, 1, 5, 63, 64, 65, 1000, 20_000]);
    let items: Vec<String> = (0..len).map(|i| (i % 7).to_string()).collect();
    format!("[{}]", items.join(","))
}

fn random_text(rng: &mut Rng) -> String {
    let len = rng.below(200);
    let bytes: Vec<u8> = (0..len).map(|_| (rng.next_u64() & 0xFF) as u8).collect();
    String::from_utf8_lossy(&bytes).into_owned()
}

fn unicode_key(rng: &mut Rng) -> String {
    rng.pick(&[
        "stäge1.face_width_mm",
        "ö",
        "stage1.fäce",
        "🙂",
        "errors.ring.µ",
        "stage1..x",
        ".",
        "a.b.c.d.e",
    ])
    .to_string()
}

/// One mutation as a `PATH=VALUE` assignment.
fn assignment(rng: &mut Rng, leaves: &[(String, String)], form: &Form) -> String {
    let (path, value) = rng.pick(leaves);
    match rng.below(10) {
        0..=3 => format!("{path}={}", rng.pick(VALUES)),
        4 | 5 => format!("{path}={}", scaled(rng, value)),
        6 => format!("{}={}", rng.pick(form.lists), huge_array(rng)),
        7 => format!("{}={}", unicode_key(rng), rng.pick(VALUES)),
        8 => format!("{}={}", form.count, rng.below(70)),
        _ => match rng.below(4) {
            0 => format!("{path}[{}]={}", rng.below(5), rng.pick(VALUES)),
            1 => path.to_string(),
            2 => format!("nonexistent_field={}", rng.pick(VALUES)),
            _ => random_text(rng),
        },
    }
}

/// A model file: the paper model, truncated, mutated line by line, or random bytes.
fn text(rng: &mut Rng, base: &str) -> String {
    match rng.below(4) {
        0 => {
            let mut cut = rng.below(base.len().max(1));
            while !base.is_char_boundary(cut) {
                cut -= 1;
            }
            base[..cut].to_string()
        }
        1 => random_text(rng),
        2 => {
            let lines: Vec<&str> = base.lines().collect();
            let k = rng.below(lines.len().max(1));
            let mut out: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
            if let Some((key, _)) = lines.get(k).and_then(|l| l.split_once(" = ")) {
                out[k] = format!("{key} = {}", rng.pick(VALUES));
            }
            out.join("\n")
        }
        _ => format!("{base}\n{} = 1\n", unicode_key(rng)),
    }
}

/// The generator: a stream of inputs from one seed.
pub struct Generator {
    rng: Rng,
    leaves: Vec<(String, String)>,
    base: String,
    topology: bool,
}

impl Generator {
    /// A generator of star-train inputs seeded with `seed`.
    pub fn new(seed: u64) -> Self {
        let base =
            preset("paper").and_then(|s| s.resolved()).and_then(|s| s.to_toml_string()).expect("paper");
        Self { rng: Rng::new(seed), leaves: leaf_paths(), base, topology: false }
    }

    /// A generator of planetary (topology form) inputs seeded with `seed`: the planetary presets
    /// with mutated fields, and the demo model's `[[member]]` file truncated or mutated.
    pub fn planetary(seed: u64) -> Self {
        Self { rng: Rng::new(seed), leaves: topology_leaf_paths(), base: topology_base(), topology: true }
    }

    /// The next input: three in four are `--set` lists of one to three mutations on a preset.
    pub fn next_input(&mut self) -> Input {
        let form = if self.topology { &TOPOLOGY_FORM } else { &STAR_FORM };
        if self.rng.below(4) == 0 {
            let t = text(&mut self.rng, &self.base);
            return if self.topology { Input::TopologyText(t) } else { Input::Text(t) };
        }
        let presets: &[&'static str] = if self.topology { &TOPOLOGY_PRESETS } else { &PRESETS };
        let preset = *self.rng.pick(presets);
        let count = 1 + self.rng.below(3);
        let sets = (0..count).map(|_| assignment(&mut self.rng, &self.leaves, form)).collect();
        if self.topology {
            Input::TopologySets { preset, sets }
        } else {
            Input::Sets { preset, sets }
        }
    }
}
