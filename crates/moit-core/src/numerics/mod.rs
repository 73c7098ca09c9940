//! Small numerics below every other layer: the inlined fdlibm sine-cosine kernels the
//! walkers' flows use ([`fdlibm`]) and the two-lane `f64` type ([`lanes::F2`]) they and the
//! Runge–Kutta stage sums compute in. Crate-internal: nothing here is part of the API.

pub(crate) mod fdlibm;
pub(crate) mod lanes;
