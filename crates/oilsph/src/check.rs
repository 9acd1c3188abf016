//! `oilsph check`: validate a case and print what a run would do.

use crate::cli::CaseArgs;
use crate::{EXIT_FAILED, EXIT_INPUT, EXIT_OK};
use oilsph_core::case::footprint::human_bytes;
use oilsph_core::particles::Kind;
use std::time::Instant;

pub(crate) fn run(args: &CaseArgs) -> i32 {
    let (case, mut sim) = match crate::load_simulation(args) {
        Ok(x) => x,
        Err(code) => return code,
    };
    for w in &sim.warnings {
        println!("warning: {w}");
    }
    let p = sim.particles.clone();
    let params = sim.params().clone();
    println!("case {} ({}): valid", case.name, case.path.display());
    let kinds = p.count_kinds();
    println!(
        "particles: {} total; fluid {}, boundary {}",
        p.len(),
        kinds[0],
        kinds[1],
    );
    let free = match oilsph_io::memory::available() {
        Ok(Some((b, source))) => format!("; {} {}", human_bytes(b), source.words()),
        _ => String::new(),
    };
    println!("{}{free}", sim.case.footprint().summary());
    for b in &sim.bodies().list {
        println!(
            "body {}: {} particles, {}{}",
            b.name,
            b.particles,
            b.motion.name(),
            if b.free_slip { ", free-slip" } else { "" }
        );
    }
    for (k, ph) in params.phases.iter().enumerate() {
        let n = p
            .phase
            .iter()
            .zip(p.kind.iter())
            .filter(|(&q, &kd)| q as usize == k && kd == Kind::Fluid)
            .count();
        println!(
            "phase {}: {} fluid particles, rho0 = {} kg/m3, c0 = {:.3} m/s, B = {:.1} Pa, gamma = {}, mu = {} Pa s",
            ph.name, n, ph.eos.rho0, ph.c0, ph.eos.b, ph.eos.gamma, ph.mu
        );
    }
    println!(
        "dx = {} m, h = {:.6} m (h/dx = {:.4}), integrator {:?}",
        params.dx,
        params.h,
        params.h / params.dx,
        case.spec.time.integrator
    );
    for line in &sim.summary {
        println!("{line}");
    }
    let dt = sim.estimate_dt();
    let end = sim.case.time.end;
    let steps = (end / dt).ceil();
    if !(dt.is_finite() && dt > 0.0 && steps.is_finite() && steps <= 1e11) {
        eprintln!(
            "error: {}: the time step would be {dt:e} s ({steps} steps to t = {end} s), which no run can take; fix: check c0, rho0, time.cfl and time.dt_fixed",
            case.path.display()
        );
        return EXIT_INPUT;
    }
    // Time a few real steps to estimate the run time.
    let probe = 3;
    let t0 = Instant::now();
    let mut ok = true;
    for _ in 0..probe {
        if sim.step().is_err() {
            ok = false;
            break;
        }
    }
    let per_step = t0.elapsed().as_secs_f64() / probe as f64;
    println!("estimated dt = {dt:.4e} s, steps to t = {end} s: {steps:.0}");
    if ok {
        println!(
            "estimated run time: {:.0} s with {} threads ({:.2} M particle-steps/s measured over {probe} steps)",
            per_step * steps,
            rayon::current_num_threads(),
            p.len() as f64 / per_step / 1e6
        );
        EXIT_OK
    } else {
        eprintln!(
            "error: {}: the case went unstable within {probe} steps; fix: reduce time.cfl, refine dx, or check the case geometry",
            case.path.display()
        );
        EXIT_FAILED
    }
}
