//! `oilsph bench`: particle-steps per second and peak memory per particle.

use crate::cli::BenchArgs;
use crate::{peak_memory_bytes, EXIT_FAILED, EXIT_OK};
use std::time::Instant;

pub(crate) fn run(args: &BenchArgs) -> i32 {
    let (case, mut sim) = match crate::load_simulation(&args.case) {
        Ok(x) => x,
        Err(code) => return code,
    };
    let n = sim.particles.len();
    let end = case.spec.time.end;
    let t0 = Instant::now();
    let mut steps = 0u64;
    loop {
        match args.steps {
            Some(s) if steps >= s => break,
            None if sim.time() >= end => break,
            _ => {}
        }
        if let Err(e) = sim.step() {
            eprintln!("error: the benchmark went unstable: {e}");
            return EXIT_FAILED;
        }
        steps += 1;
    }
    let wall = t0.elapsed().as_secs_f64();
    let pss = n as f64 * steps as f64 / wall;
    let mem = peak_memory_bytes();
    println!("case: {}", case.name);
    println!("integrator: {:?}", case.spec.time.integrator);
    println!("threads: {}", rayon::current_num_threads());
    println!("particles: {n}");
    println!("steps: {steps}");
    println!("simulated time: {:.6} s", sim.time());
    println!("wall seconds: {wall:.3}");
    println!("particle-steps per second: {pss:.4e}");
    match mem {
        Some(m) => println!(
            "peak memory: {:.1} MiB, {:.0} bytes per particle",
            m as f64 / 1048576.0,
            m as f64 / n as f64
        ),
        None => println!("peak memory: unknown on this platform"),
    }
    EXIT_OK
}
