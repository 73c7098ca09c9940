//! `cpg::Network` (issue 20): unlinked cells are the single oscillator bit for bit, the
//! time shift moves a cell along its own cycle, and links with phase biases lock the cells
//! at the lag the bias asks for.

use moit::cpg::{Matsuoka, Network, advance_system};
use moit::hybrid::HybridSystem;
use moit::integrate::Method;
use moit::sim::{SimOptions, Simulation, Trace};

fn options() -> SimOptions {
    SimOptions {
        integrator: Method::dop853(1e-11),
        t_max: 1e3,
        ..SimOptions::default()
    }
}

#[test]
fn unlinked_cells_are_the_single_oscillator_bit_for_bit() {
    let cell = Matsuoka::default();
    let net = Network::uniform(cell, 3).unwrap();
    let x = [
        0.3, 0.1, -0.2, 0.05, 0.0, 0.2, 0.4, 0.1, -0.5, 0.0, 0.1, 0.3,
    ];
    let u = [0.7, -0.2, 0.0];
    let mut dx = [0.0; 12];
    net.flow(0, 0.0, &x, &u, &mut dx);
    for i in 0..3 {
        let mut d = [0.0; 4];
        cell.flow(0, 0.0, &x[4 * i..4 * i + 4], &[u[i]], &mut d);
        assert_eq!(&dx[4 * i..4 * i + 4], &d, "cell {i}");
    }
    // Links of weight zero everywhere are no links.
    let zero = net.clone().with_links(3, |_, _| (0.0, 1.0), 6.0).unwrap();
    assert!(zero.links().is_none());
}

#[test]
fn a_time_shift_by_the_period_returns_to_the_cycle() {
    let cell = Matsuoka::default();
    let cycle = cell.limit_cycle(options()).unwrap();
    let mut x = cycle.state;
    advance_system(&cell, &mut x, cycle.period, options()).unwrap();
    for (a, b) in x.iter().zip(cycle.state) {
        assert!((a - b).abs() < 1e-8, "{x:?} vs {:?}", cycle.state);
    }
    // Half a period lands on the mirror state (the cycle is symmetric under swapping the
    // neurons), not back on the start.
    let mut half = cycle.state;
    advance_system(&cell, &mut half, 0.5 * cycle.period, options()).unwrap();
    assert!((half[0] - cycle.state[2]).abs() < 1e-8 && (half[2] - cycle.state[0]).abs() < 1e-8);
    assert!(advance_system(&cell, &mut half, -1.0, options()).is_err());
}

/// The lag of cell 1 behind cell 0 in periods of cell 0, in [0, 1), measured from the
/// upward zero crossings of the outputs over the last periods of a 60 s run.
fn locked_lag(net: &Network) -> f64 {
    let mut x = vec![0.0; 8];
    x[..4].copy_from_slice(&[0.5, 0.0, 0.0, 0.0]);
    x[4..].copy_from_slice(&[0.0, 0.0, 0.5, 0.1]);
    let mut sim = Simulation::new(net, 0, &x, options()).unwrap();
    let mut trace = Trace::sampled(&sim, 1e-3);
    sim.run_until(60.0, &mut trace);
    let rises = |i: usize| -> Vec<f64> {
        let y: Vec<(f64, f64)> = trace
            .rows
            .iter()
            .map(|r| (r.t, net.output(&r.x, i)))
            .collect();
        y.windows(2)
            .filter(|w| w[0].1 < 0.0 && w[1].1 >= 0.0 && w[0].0 > 40.0)
            .map(|w| w[0].0 + (w[1].0 - w[0].0) * (-w[0].1) / (w[1].1 - w[0].1))
            .collect()
    };
    let (a, b) = (rises(0), rises(1));
    let period = (a[a.len() - 1] - a[0]) / (a.len() - 1) as f64;
    let last = a[a.len() - 2];
    let next = b.iter().find(|t| **t >= last).unwrap();
    ((next - last) / period).rem_euclid(1.0)
}

#[test]
fn links_lock_the_cells_at_the_phase_bias() {
    let cell = Matsuoka::default();
    let omega = 2.0 * std::f64::consts::PI / cell.limit_cycle(options()).unwrap().period;
    let pair = |w: f64, bias: f64| {
        Network::uniform(cell, 2)
            .unwrap()
            .with_links(
                2,
                |i, j| match (i, j) {
                    (1, 0) => (w, bias),
                    (0, 1) => (w, -bias),
                    _ => (0.0, 0.0),
                },
                omega,
            )
            .unwrap()
    };
    // An input inhibits the first neuron when positive: a positive weight pushes a cell
    // against its neighbour (anti-phase), a negative one with it (in phase).
    let anti = locked_lag(&pair(0.5, 0.0));
    assert!((anti - 0.5).abs() < 0.02, "anti-phase lag {anti}");
    let inphase = locked_lag(&pair(-0.5, 0.0));
    assert!(inphase.min(1.0 - inphase) < 0.02, "in-phase lag {inphase}");
    // A bias of a quarter turn: cell 1 follows cell 0 a quarter period late.
    let quarter = locked_lag(&pair(-0.5, std::f64::consts::FRAC_PI_2));
    eprintln!("anti {anti:.4}, in phase {inphase:.4}, quarter {quarter:.4}");
    assert!((quarter - 0.25).abs() < 0.05, "quarter-bias lag {quarter}");
}
