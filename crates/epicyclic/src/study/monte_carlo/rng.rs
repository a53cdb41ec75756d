//! Counter-based random numbers: Philox4x32-10 (Salmon et al., SC'11; Random123), addressed by
//! (seed, sample index, source id, stream) as MONTECARLO.md §5.1 lays out.
//!
//! A draw is a pure function of its address: the key is the 64-bit seed, the counter is
//! (sample low 32 bits, sample high 32 bits, source id, stream). No state is carried from one
//! draw to the next, so results do not depend on the thread count, the chunk order or resuming.
//! No crate in the dependency set implements this exact round function and key schedule, so the
//! ~30 lines are written here and tested against the Random123 known answers (MC16).

const M0: u32 = 0xD251_1F53;
const M1: u32 = 0xCD9E_8D57;
const W0: u32 = 0x9E37_79B9;
const W1: u32 = 0xBB67_AE85;

/// RNG layout version written into every manifest (`rng_layout = 1`).
pub const RNG_LAYOUT: u32 = 1;

/// Streams (low 8 bits of the fourth counter word).
pub mod stream {
    /// Main sample, pick-freeze base A.
    pub const MAIN: u32 = 0;
    /// Pick-freeze base B.
    pub const PICK_FREEZE_B: u32 = 1;
    /// Validation of an inverse design.
    pub const VALIDATION: u32 = 2;
    /// Bootstrap.
    pub const BOOTSTRAP: u32 = 3;
}

fn mulhilo(a: u32, b: u32) -> (u32, u32) {
    let p = u64::from(a) * u64::from(b);
    ((p >> 32) as u32, p as u32)
}

/// Philox4x32 with 10 rounds: the four output words for `counter` under `key`.
pub fn philox4x32_10(key: [u32; 2], counter: [u32; 4]) -> [u32; 4] {
    let (mut k, mut c) = (key, counter);
    for round in 0..10 {
        if round > 0 {
            k[0] = k[0].wrapping_add(W0);
            k[1] = k[1].wrapping_add(W1);
        }
        let (hi0, lo0) = mulhilo(M0, c[0]);
        let (hi1, lo1) = mulhilo(M1, c[2]);
        c = [hi1 ^ c[1] ^ k[0], lo1, hi0 ^ c[3] ^ k[1], lo0];
    }
    c
}

/// Two uniforms in [0, 1 − 2⁻⁵³] with 53 random bits each, from one generator call.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UniformPair {
    /// From words 0 and 1 (amplitude, or the scalar value).
    pub u1: f64,
    /// From words 2 and 3 (phase).
    pub u2: f64,
}

fn to_unit(hi: u32, lo: u32) -> f64 {
    let bits = (u64::from(hi >> 5) << 26) | u64::from(lo >> 6);
    bits as f64 * (1.0 / 9_007_199_254_740_992.0)
}

/// The uniform pair at address (seed, sample, source id, stream).
pub fn uniforms(seed: u64, sample: u64, source: u32, stream: u32) -> UniformPair {
    let key = [seed as u32, (seed >> 32) as u32];
    let w = philox4x32_10(key, [sample as u32, (sample >> 32) as u32, source, stream]);
    UniformPair { u1: to_unit(w[0], w[1]), u2: to_unit(w[2], w[3]) }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// MC16: the Random123 known-answer tests for Philox4x32-10 and the layout check of §5.1.
    #[test]
    fn philox_known_answers() {
        assert_eq!(philox4x32_10([0, 0], [0, 0, 0, 0]), [0x6627e8d5, 0xe169c58d, 0xbc57ac4c, 0x9b00dbd8]);
        assert_eq!(
            philox4x32_10([u32::MAX, u32::MAX], [u32::MAX; 4]),
            [0x408f276d, 0x41c83b0e, 0xa20bc7c6, 0x6d5451fd]
        );
        assert_eq!(
            philox4x32_10([0xa4093822, 0x299f31d0], [0x243f6a88, 0x85a308d3, 0x13198a2e, 0x03707344]),
            [0xd16cfe09, 0x94fdcceb, 0x5001e420, 0x24126ea1]
        );
        assert_eq!(philox4x32_10([2026, 0], [0, 0, 0, 0]), [0x6e5b28e3, 0x85b7be5b, 0xb3ceb6b8, 0x4be9bf2c]);
    }

    /// §5.1 layout: sample 0, source 0 (E_I) of seed 2026 gives the stated uniforms exactly
    /// (53-bit integers divided by 2⁵³ are exact in binary64).
    #[test]
    #[allow(clippy::excessive_precision)] // the spec's 17 significant digits, verbatim
    fn uniform_layout_matches_the_spec() {
        let u = uniforms(2026, 0, 0, 0);
        assert_eq!(u.u1, 0.431_078_490_036_241_32);
        assert_eq!(u.u2, 0.702_372_948_054_488_24);
    }

    /// The largest words give the largest uniform 1 − 2⁻⁵³ < 1, the smallest give 0.
    #[test]
    fn uniforms_stay_in_the_half_open_interval() {
        assert_eq!(to_unit(u32::MAX, u32::MAX), 1.0 - f64::EPSILON / 2.0);
        assert_eq!(to_unit(0, 0), 0.0);
    }
}
