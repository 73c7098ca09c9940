//! The thesis's retargeting ratios (6.2.2): the mass distribution ratio `α_m = m_h / m_s`,
//! the leg length ratio `α_l = l_t / l_s` and the unbalanced mass ratio `α_b` = left / right
//! leg mass, each a walker built from another that keeps the total mass
//! `m_h + 2 m_t + 2 m_s`, the leg length `L`, the thigh/shank mass ratio `m_t / m_s` and
//! where the masses sit along each segment (as fractions of its length). The parameters
//! `alpha_m` and `alpha_l` of [`super::KNEED_WALKER_PARAMS`] apply them in
//! [`KneedWalker::from_params`]; `alpha_b` is a field.

use super::KneedWalker;

impl KneedWalker {
    /// The mass distribution ratio `α_m = m_h / m_s` (thesis 6.2.2).
    pub fn mass_ratio(&self) -> f64 {
        self.m_h / self.m_s
    }

    /// The leg length ratio `α_l = l_t / l_s` (thesis 6.2.2).
    pub fn length_ratio(&self) -> f64 {
        self.thigh_length() / self.shank_length()
    }

    /// This walker with the unbalanced mass ratio `α_b` = left / right leg mass (thesis
    /// 6.2.2): the left leg's thigh and shank become `2 α_b / (1 + α_b) (m_t, m_s)`, the
    /// right leg's `2 / (1 + α_b) (m_t, m_s)`, keeping the total mass, each leg's
    /// thigh/shank ratio and where the masses sit ([`Self::leg_mass_factors`]).
    ///
    /// ```
    /// use moit_core::models::KneedWalker;
    /// let w = KneedWalker::default();
    /// let u = w.with_unbalance_ratio(1.3);
    /// let (left, right) = u.leg_mass_factors();
    /// assert!((left / right - 1.3).abs() < 1e-12 && (left + right - 2.0).abs() < 1e-12);
    /// assert_eq!(u.total_mass(), w.total_mass());
    /// ```
    pub fn with_unbalance_ratio(self, alpha_b: f64) -> Self {
        Self { alpha_b, ..self }
    }

    /// This walker with the mass distribution ratio `α_m = m_h / m_s` (thesis 6.2.2),
    /// keeping the total mass `m_h + 2 (m_t + m_s)` and the thigh/shank mass ratio
    /// `m_t / m_s`: `m_s = M / (α_m + 2 (1 + m_t/m_s))`, `m_t = (m_t/m_s) m_s`,
    /// `m_h = α_m m_s`.
    ///
    /// ```
    /// use moit_core::models::KneedWalker;
    /// let w = KneedWalker::default();
    /// let h = w.with_mass_ratio(14.0);
    /// assert!((h.mass_ratio() - 14.0).abs() < 1e-12);
    /// assert!((h.total_mass() - w.total_mass()).abs() < 1e-12);
    /// assert!((h.m_t / h.m_s - w.m_t / w.m_s).abs() < 1e-12);
    /// ```
    pub fn with_mass_ratio(self, alpha_m: f64) -> Self {
        let r = self.m_t / self.m_s;
        let m_s = self.total_mass() / (alpha_m + 2.0 * (1.0 + r));
        Self {
            m_h: alpha_m * m_s,
            m_t: r * m_s,
            m_s,
            ..self
        }
    }

    /// This walker with the leg length ratio `α_l = l_t / l_s` (thesis 6.2.2), keeping the
    /// leg length `L` and where each mass sits along its segment: `l_s = L / (1 + α_l)`,
    /// `l_t = α_l l_s`, `a1, b1` scaled with `l_s`, `a2, b2` with `l_t`.
    ///
    /// ```
    /// use moit_core::models::KneedWalker;
    /// let w = KneedWalker::default();
    /// let s = w.with_length_ratio(0.5);
    /// assert!((s.length_ratio() - 0.5).abs() < 1e-12);
    /// assert!((s.leg_length() - w.leg_length()).abs() < 1e-12);
    /// ```
    pub fn with_length_ratio(self, alpha_l: f64) -> Self {
        let l = self.leg_length();
        let ls = l / (1.0 + alpha_l);
        let lt = alpha_l * ls;
        let (ks, kt) = (ls / self.shank_length(), lt / self.thigh_length());
        Self {
            a1: self.a1 * ks,
            b1: self.b1 * ks,
            a2: self.a2 * kt,
            b2: self.b2 * kt,
            ..self
        }
    }
}
