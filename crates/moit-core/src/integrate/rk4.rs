//! Classic fourth-order Runge–Kutta with cubic Hermite dense output.

/// RK4 stages and the endpoints of the last step (for Hermite interpolation).
#[derive(Debug, Clone)]
pub(crate) struct Rk4 {
    k2: Vec<f64>,
    k3: Vec<f64>,
    k4: Vec<f64>,
    tmp: Vec<f64>,
    x0: Vec<f64>,
    f0: Vec<f64>,
    x1: Vec<f64>,
    f1: Vec<f64>,
    h: f64,
}

impl Rk4 {
    pub(crate) fn new(n: usize) -> Self {
        let z = vec![0.0; n];
        Self {
            k2: z.clone(),
            k3: z.clone(),
            k4: z.clone(),
            tmp: z.clone(),
            x0: z.clone(),
            f0: z.clone(),
            x1: z.clone(),
            f1: z,
            h: 0.0,
        }
    }

    /// One RK4 step; `f1 = f(t + h, x1)` is evaluated so the next step (FSAL-like) and
    /// the Hermite interpolant ([`Self::build_dense`]) can use it.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn attempt<F: FnMut(f64, &[f64], &mut [f64])>(
        &mut self,
        f: &mut F,
        t: f64,
        x: &[f64],
        f0: &[f64],
        h: f64,
        x1: &mut [f64],
        f1: &mut [f64],
    ) {
        let n = x.len();
        for i in 0..n {
            self.tmp[i] = x[i] + 0.5 * h * f0[i];
        }
        f(t + 0.5 * h, &self.tmp, &mut self.k2);
        for i in 0..n {
            self.tmp[i] = x[i] + 0.5 * h * self.k2[i];
        }
        f(t + 0.5 * h, &self.tmp, &mut self.k3);
        for i in 0..n {
            self.tmp[i] = x[i] + h * self.k3[i];
        }
        f(t + h, &self.tmp, &mut self.k4);
        for i in 0..n {
            x1[i] = x[i] + h / 6.0 * (f0[i] + 2.0 * (self.k2[i] + self.k3[i]) + self.k4[i]);
        }
        f(t + h, x1, f1);
    }

    /// Keep the endpoints of a step for the Hermite interpolant.
    pub(crate) fn build_dense(&mut self, x: &[f64], f0: &[f64], x1: &[f64], f1: &[f64], h: f64) {
        self.x0.copy_from_slice(x);
        self.f0.copy_from_slice(f0);
        self.x1.copy_from_slice(x1);
        self.f1.copy_from_slice(f1);
        self.h = h;
    }

    /// Cubic Hermite interpolation through both endpoints and their derivatives.
    pub(crate) fn dense(&self, theta: f64, out: &mut [f64]) {
        super::hermite(theta, self.h, &self.x0, &self.f0, &self.x1, &self.f1, out);
    }
}
