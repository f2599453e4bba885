//! Cost of one call of `math::exp` and `math::ln` against `libm`'s and the platform's
//! (nanoseconds a call, medians of 9 batches): latency (each argument depends on the last
//! result) and throughput (independent arguments). A benchmark, not a test.
//! Run: `cargo run --release --example math_cost`.

use ringpack::math;
use std::hint::black_box;
use std::time::Instant;

fn median_ns(mut batch: impl FnMut() -> f64, calls: usize) -> f64 {
    let mut samples: Vec<f64> = (0..9)
        .map(|_| {
            let start = Instant::now();
            black_box(batch());
            start.elapsed().as_secs_f64() * 1e9 / calls as f64
        })
        .collect();
    samples.sort_by(f64::total_cmp);
    samples[4]
}

fn main() {
    const CALLS: usize = 2_000_000;
    let exps: [(&str, fn(f64) -> f64); 3] =
        [("math::exp", math::exp), ("libm::exp", libm::exp), ("f64::exp (platform)", f64::exp)];
    let lns: [(&str, fn(f64) -> f64); 3] =
        [("math::ln", math::ln), ("libm::log", libm::log), ("f64::ln (platform)", f64::ln)];
    for (name, f) in exps {
        // Latency: x_{n+1} = f(x_n) * c - d stays in [-20, 20].
        let latency = median_ns(
            || {
                let mut x = 0.3;
                for _ in 0..CALLS {
                    x = f(x) * 1e-9 - 3.0 + 0.1 * x;
                }
                x
            },
            CALLS,
        );
        let arguments: Vec<f64> = (0..1024).map(|i| -20.0 + 40.0 * i as f64 / 1024.0).collect();
        let throughput = median_ns(
            || {
                let mut sum = 0.0;
                for _ in 0..CALLS / 1024 {
                    for &x in &arguments {
                        sum += f(black_box(x));
                    }
                }
                sum
            },
            CALLS / 1024 * 1024,
        );
        println!("{name:22} latency {latency:5.2} ns, throughput {throughput:5.2} ns");
    }
    for (name, f) in lns {
        let latency = median_ns(
            || {
                let mut x = 1e-6;
                for _ in 0..CALLS {
                    x = 1e-6 + 1e-8 * f(x);
                }
                x
            },
            CALLS,
        );
        let arguments: Vec<f64> = (0..1024).map(|i| 1e-9 * 1.0137f64.powi(i)).collect();
        let throughput = median_ns(
            || {
                let mut sum = 0.0;
                for _ in 0..CALLS / 1024 {
                    for &x in &arguments {
                        sum += f(black_box(x));
                    }
                }
                sum
            },
            CALLS / 1024 * 1024,
        );
        println!("{name:22} latency {latency:5.2} ns, throughput {throughput:5.2} ns");
    }
}
