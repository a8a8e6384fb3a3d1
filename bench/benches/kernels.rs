//! Timings of vmath's kernels (`cargo bench -p inloop-bench --bench kernels`): per element, on 1e5
//! arguments over each function's working range, the slice kernel, the scalar function
//! and `libm`'s, which vmath replaced. The engine's own work is timed by
//! `cargo bench -p inloop-bench --bench work` (bench/src/work.rs), beside the peers by `./build.sh bench`.

use std::hint::black_box;

use inloop_core::{kernel_path, vmath, with_kernel_path, KernelPath, Rng};

use inloop_bench::timing;
use timing::measure;

const N: usize = 100_000;

type Kernel = (
    &'static str,
    fn(&[f64], &mut [f64]),
    fn(f64) -> f64,
    fn(f64) -> f64,
    f64,
    f64,
);

fn main() {
    let kernels: [Kernel; 5] = [
        ("exp", vmath::exp_to, vmath::exp, libm::exp, -20.0, 20.0),
        (
            "expm1",
            vmath::expm1_to,
            vmath::expm1,
            libm::expm1,
            -2.0,
            2.0,
        ),
        ("log", vmath::log_to, vmath::log, libm::log, 1e-3, 1e3),
        (
            "log1p",
            vmath::log1p_to,
            vmath::log1p,
            libm::log1p,
            -0.5,
            2.0,
        ),
        ("erf", vmath::erf_to, vmath::erf, libm::erf, -4.0, 4.0),
    ];
    let mut rng = Rng::seed_from_u64(1);
    let mut timings = Vec::new();
    let mut out = vec![0.0; N];
    for (name, to, scalar, libm_fn, lo, hi) in kernels {
        let xs: Vec<f64> = (0..N).map(|_| rng.uniform(lo, hi)).collect();
        let id = |what: &str| format!("{name}_{what}");
        timings.push(measure(
            &id("slice"),
            &format!("{name}: slice kernel, 1e5 ({})", kernel_path().name()),
            21,
            5,
            || {
                to(black_box(&xs), &mut out);
                black_box(&out);
            },
        ));
        // Every path this machine has, forced, beside the dispatched one.
        for path in KernelPath::ALL {
            let timed = with_kernel_path(path, || {
                measure(
                    &id(&format!("slice_{}", path.name())),
                    &format!("{name}: slice kernel, 1e5, forced {}", path.name()),
                    21,
                    5,
                    || {
                        to(black_box(&xs), &mut out);
                        black_box(&out);
                    },
                )
            });
            timings.extend(timed);
        }
        timings.push(measure(
            &id("scalar"),
            &format!("{name}: scalar vmath, 1e5"),
            21,
            5,
            || {
                for (o, &x) in out.iter_mut().zip(&xs) {
                    *o = scalar(black_box(x));
                }
                black_box(&out);
            },
        ));
        timings.push(measure(
            &id("libm"),
            &format!("{name}: libm, 1e5"),
            21,
            5,
            || {
                for (o, &x) in out.iter_mut().zip(&xs) {
                    *o = libm_fn(black_box(x));
                }
                black_box(&out);
            },
        ));
    }
    let log_w: Vec<f64> = (0..N).map(|_| rng.gaussian(-3000.0, 2.0)).collect();
    let max = log_w.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    timings.push(measure("ess_sums", "exp_shifted_sums, 1e5", 21, 5, || {
        black_box(vmath::exp_shifted_sums(black_box(&log_w), max));
    }));
    println!("per element: divide by 1e5 (us per 1e5 = ns per element x 100)");
    timing::print_table(&timings);
    timing::write_json_if_asked(
        &timings,
        &[("kernel_path", kernel_path().name().to_string())],
    );
}
