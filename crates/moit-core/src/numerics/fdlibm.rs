//! `sin` and `cos` for the walkers' flows: fdlibm's kernels (`__kernel_sin`,
//! `__kernel_cos`) inlined for `|x| ≤ π/4`, one angle or two at once in
//! [`F2`] lanes, bit-identical either way. The kneed walker's flow evaluates three
//! sine-cosine pairs per call; `f64::sin_cos` is a call into libm that makes the flow keep
//! its live values on the stack around it.

use super::lanes::F2;

/// fdlibm's `__kernel_sin` / `__kernel_cos` minimax coefficients on [-π/4, π/4], with
/// fdlibm's digits (which say more than an f64 holds).
#[allow(clippy::excessive_precision)]
mod coefficients {
    pub(super) const S1: f64 = -1.666_666_666_666_663_243_48e-1;
    pub(super) const S2: f64 = 8.333_333_333_322_489_461_24e-3;
    pub(super) const S3: f64 = -1.984_126_982_985_794_931_34e-4;
    pub(super) const S4: f64 = 2.755_731_370_707_006_767_89e-6;
    pub(super) const S5: f64 = -2.505_076_025_340_686_341_95e-8;
    pub(super) const S6: f64 = 1.589_690_995_211_550_102_21e-10;
    pub(super) const C1: f64 = 4.166_666_666_666_660_190_37e-2;
    pub(super) const C2: f64 = -1.388_888_888_887_410_957_49e-3;
    pub(super) const C3: f64 = 2.480_158_728_947_672_941_78e-5;
    pub(super) const C4: f64 = -2.755_731_435_139_066_330_35e-7;
    pub(super) const C5: f64 = 2.087_572_321_298_174_827_90e-9;
    pub(super) const C6: f64 = -1.135_964_755_778_819_482_65e-11;
}
use coefficients::*;

/// `(sin x, cos x)`: inlined fdlibm kernels for `|x| ≤ π/4` (under 1 ulp; the walker's
/// angles and the slope lie there in any gait), `f64::sin_cos` elsewhere (and for NaN).
#[inline(always)]
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    if x.abs() <= std::f64::consts::FRAC_PI_4 {
        let z = x * x;
        let w = z * z;
        let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
        let s = x + z * x * (S1 + z * r);
        let r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
        let hz = 0.5 * z;
        let one_minus_hz = 1.0 - hz;
        let c = one_minus_hz + (((1.0 - one_minus_hz) - hz) + z * r);
        (s, c)
    } else {
        sin_cos_std(x)
    }
}

/// [`sin_cos`] of two angles at once: the same kernels in two lanes (about half the
/// instructions of two calls), bit-identical to two calls.
#[inline(always)]
pub(crate) fn sin_cos2(a: f64, b: f64) -> ((f64, f64), (f64, f64)) {
    use std::f64::consts::FRAC_PI_4;
    if a.abs() <= FRAC_PI_4 && b.abs() <= FRAC_PI_4 {
        let c = F2::splat;
        let x = F2([a, b]);
        let z = x * x;
        let w = z * z;
        let r = c(S2) + z * (c(S3) + z * c(S4)) + z * w * (c(S5) + z * c(S6));
        let s = x + z * x * (c(S1) + z * r);
        let r = z * (c(C1) + z * (c(C2) + z * c(C3))) + w * w * (c(C4) + z * (c(C5) + z * c(C6)));
        let hz = c(0.5) * z;
        let one_minus_hz = c(1.0) - hz;
        let co = one_minus_hz + (((c(1.0) - one_minus_hz) - hz) + z * r);
        ((s.0[0], co.0[0]), (s.0[1], co.0[1]))
    } else {
        (sin_cos(a), sin_cos(b))
    }
}

/// The general case of [`sin_cos`], out of line: a call in the inlined fast path would
/// make the flow keep its live values on the stack around it.
#[cold]
#[inline(never)]
fn sin_cos_std(x: f64) -> (f64, f64) {
    x.sin_cos()
}

#[cfg(test)]
mod tests {
    use super::sin_cos;

    #[test]
    fn inlined_sin_cos_is_within_an_ulp_of_std() {
        let n = 200_000;
        let (mut worst_s, mut worst_c) = (0.0f64, 0.0f64);
        for i in 0..=n {
            let x = std::f64::consts::FRAC_PI_4 * (2.0 * i as f64 / n as f64 - 1.0);
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            worst_s =
                worst_s.max((s - s0).abs() / (f64::EPSILON * s0.abs().max(f64::MIN_POSITIVE)));
            worst_c = worst_c.max((c - c0).abs() / (f64::EPSILON * c0.abs()));
        }
        // Both are faithfully rounded: they differ by at most one ulp (2 ε relative).
        assert!(worst_s <= 2.0 && worst_c <= 2.0, "{worst_s} {worst_c}");
        for x in [0.0, -0.0, 1e-300, -1e-8, 0.785, 0.786, 1.0, -3.0, 100.0] {
            let (s, c) = sin_cos(x);
            assert!(
                (s - x.sin()).abs() <= 2.0 * f64::EPSILON * x.sin().abs(),
                "sin {x}"
            );
            assert!(
                (c - x.cos()).abs() <= 2.0 * f64::EPSILON * x.cos().abs(),
                "cos {x}"
            );
        }
        assert!(sin_cos(f64::NAN).0.is_nan() && sin_cos(f64::INFINITY).1.is_nan());
    }

    #[test]
    fn two_lane_sin_cos_is_two_calls_bit_for_bit() {
        let xs = [
            0.0, -0.0, 1e-300, -1e-8, 0.3, -0.6, 0.785, 0.786, 1.0, -3.0, 100.0,
        ];
        for &a in &xs {
            for &b in &xs {
                let ((sa, ca), (sb, cb)) = super::sin_cos2(a, b);
                let bits = |p: (f64, f64)| (p.0.to_bits(), p.1.to_bits());
                assert_eq!(
                    (bits((sa, ca)), bits((sb, cb))),
                    (bits(sin_cos(a)), bits(sin_cos(b)))
                );
            }
        }
        for i in 0..=10_000 {
            let a = std::f64::consts::FRAC_PI_4 * (2.0 * i as f64 / 10_000.0 - 1.0);
            let b = -0.37 * a + 0.1;
            let ((sa, ca), (sb, cb)) = super::sin_cos2(a, b);
            assert_eq!(
                [sa, ca, sb, cb].map(f64::to_bits),
                [sin_cos(a).0, sin_cos(a).1, sin_cos(b).0, sin_cos(b).1].map(f64::to_bits)
            );
        }
        let ((s, _), (_, c)) = super::sin_cos2(f64::NAN, 0.1);
        assert!(s.is_nan() && !c.is_nan());
    }
}
