//! Sweep throughput (points per second) of 1-D slope sweeps on 1 and 2 threads — the
//! entrained kneed walker (issue 5's benchmark) and the rimless wheel — through the
//! library functions `moit sweep` uses (metrics and the ordered, windowed row writer); the
//! rows go to a counting sink, not to disk.
//!
//! ```text
//!   cargo bench -p moit-cli --bench sweep
//! ```

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use moit_cli::common::{MetricsArgs, OutputFile, ScenarioArgs, ThreadsArgs};
use moit_cli::sweep::{Shard, SweepArgs, prepare, run_rows};

fn bench(c: &mut Criterion, scenario: &str, vary: String, points: usize) {
    let args = SweepArgs {
        scenario: ScenarioArgs {
            scenario: scenario.into(),
            set: Vec::new(),
        },
        vary: vec![vary],
        list: None,
        output: OutputFile {
            output: "unused.csv".into(),
        },
        threads: ThreadsArgs { threads: None },
        shard: None,
        resume: false,
        metrics: MetricsArgs {
            tol: 1e-6,
            max_returns: 200,
        },
    };
    let sweep = prepare(&args).expect("a valid sweep");
    let mut group = c.benchmark_group(format!("sweep/{scenario}-slope"));
    group.throughput(Throughput::Elements(points as u64));
    group.sample_size(10);
    for threads in [1, 2] {
        group.bench_function(format!("{threads}-threads"), |b| {
            b.iter(|| {
                let mut rows = 0usize;
                run_rows(&sweep, Shard::ALL, 0, threads, &mut |_row| {
                    rows += 1;
                    Ok(())
                })
                .expect("the sweep runs");
                assert_eq!(rows, points);
            })
        });
    }
    group.finish();
}

fn sweep_throughput(c: &mut Criterion) {
    bench(c, "kneed-walker-cpg", "slope=0:0.06:16".into(), 16);
    bench(c, "rimless-wheel", "slope=0.08:0.3:64".into(), 64);
}

criterion_group!(benches, sweep_throughput);
criterion_main!(benches);
