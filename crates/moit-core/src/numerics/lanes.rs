//! Two lanes of `f64` that the compiler keeps in one SSE2 register: the walker's paired
//! sine-cosine kernel and the Runge–Kutta stage sums use them. Each lane does exactly the
//! scalar operations (no fused multiply-add), so the bits are those of scalar code.

/// Two `f64`s, operated on elementwise.
#[derive(Clone, Copy)]
pub(crate) struct F2(pub(crate) [f64; 2]);

impl F2 {
    /// Both lanes `v`.
    #[inline(always)]
    pub(crate) fn splat(v: f64) -> Self {
        F2([v, v])
    }
}

impl std::ops::Add for F2 {
    type Output = F2;
    #[inline(always)]
    fn add(self, o: F2) -> F2 {
        F2([self.0[0] + o.0[0], self.0[1] + o.0[1]])
    }
}

impl std::ops::Sub for F2 {
    type Output = F2;
    #[inline(always)]
    fn sub(self, o: F2) -> F2 {
        F2([self.0[0] - o.0[0], self.0[1] - o.0[1]])
    }
}

impl std::ops::Mul for F2 {
    type Output = F2;
    #[inline(always)]
    fn mul(self, o: F2) -> F2 {
        F2([self.0[0] * o.0[0], self.0[1] * o.0[1]])
    }
}
