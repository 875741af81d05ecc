//! A soak of the vector env: many random-action `BatchEnv` steps, checking every observation,
//! reward and reward term the batch hands out.
//!
//! Four episode sources (the random encounter generator, with and without range-finder sectors and
//! the disturbance features; the Imazu cases; the thesis situations) share the step budget. Actions
//! are uniform in [−1.3, 1.3] (beyond the box on purpose: the env clips them), drawn from a
//! `ChaCha8Rng` seeded 0; `SAME_STEP` autoreset, so the final observation of every ended episode is
//! checked too. A bad value is a NaN or infinite observation, one outside its declared bounds, or a
//! non-finite reward or term; an error from a step (a state that stopped being finite) is counted
//! and printed, and the batch reset. Not a test (it runs for minutes):
//!
//! `nice -n 10 cargo run --release -p colregs-env --example soak -- [STEPS] [MAX_SECONDS]`
//!
//! (default 10⁸ env steps, no time cap). Prints the counts and the rate.

use std::sync::Arc;
use std::time::Instant;

use colregs_env::gym::{
    obs, Autoreset, BatchBuffers, BatchEnv, EnvConfig, ImazuSource, ObsConfig, SourceConfig,
    ThesisSource,
};
use colregs_env::presets::RandomConfig;
use colregs_env::reward::N_TERMS;
use colregs_env::CoreFactory;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Envs per batch (below `PARALLEL_FROM`: stepped on the calling thread).
const N: usize = 32;

#[derive(Default)]
struct Counts {
    steps: u64,
    episodes: u64,
    bad_obs: u64,
    bad_rewards: u64,
    errors: u64,
}

fn configs() -> Vec<(&'static str, EnvConfig)> {
    let random = EnvConfig::default();
    let sectors = EnvConfig {
        source: SourceConfig::Random(RandomConfig::default()),
        observation: ObsConfig {
            sectors: 16,
            disturbances: true,
            ..ObsConfig::default()
        },
        ..EnvConfig::default()
    };
    let imazu = EnvConfig {
        source: SourceConfig::Imazu(ImazuSource::default()),
        ..EnvConfig::default()
    };
    let thesis = EnvConfig {
        source: SourceConfig::Thesis(ThesisSource { name: None }),
        ..EnvConfig::default()
    };
    vec![
        ("random", random),
        ("random+sectors+disturbances", sectors),
        ("imazu", imazu),
        ("thesis", thesis),
    ]
}

fn soak(config: EnvConfig, steps: u64, deadline: Instant, rng: &mut ChaCha8Rng) -> Counts {
    let lo = obs::low(&config.observation);
    let hi = obs::high(&config.observation);
    let mut b = BatchEnv::new(config, N, Arc::new(CoreFactory), Autoreset::SameStep).expect("env");
    let d = b.obs_dim();
    let ad = b.action_dim();
    let mut o = vec![0.0f32; N * d];
    let mut rewards = vec![0.0f64; N];
    let mut terminated = vec![false; N];
    let mut truncated = vec![false; N];
    let mut terms = vec![0.0f64; N * N_TERMS];
    let mut actions = vec![0.0f32; N * ad];
    let mut c = Counts::default();
    let bad = |row: &[f32]| {
        row.iter()
            .enumerate()
            .filter(|(i, x)| !(x.is_finite() && **x >= lo[*i] && **x <= hi[*i]))
            .count() as u64
    };
    b.reset(Some(0), &mut o).expect("reset");
    c.bad_obs += o.chunks(d).map(bad).sum::<u64>();
    while c.steps < steps && Instant::now() < deadline {
        for _ in 0..1000 {
            if c.steps >= steps {
                break;
            }
            for a in actions.iter_mut() {
                *a = rng.gen_range(-1.3f32..1.3f32);
            }
            let out = BatchBuffers {
                obs: &mut o,
                rewards: &mut rewards,
                terminated: &mut terminated,
                truncated: &mut truncated,
                terms: &mut terms,
            };
            if let Err(e) = b.step(&actions, out) {
                c.errors += 1;
                eprintln!("step error after {} steps: {e}", c.steps);
                b.reset(None, &mut o).expect("reset");
                continue;
            }
            c.steps += N as u64;
            c.bad_obs += o.chunks(d).map(bad).sum::<u64>();
            c.bad_rewards += rewards.iter().filter(|r| !r.is_finite()).count() as u64;
            c.bad_rewards += terms.iter().filter(|r| !r.is_finite()).count() as u64;
            let fin = b.final_observations();
            for (k, &ended) in b.final_mask().iter().enumerate() {
                if ended {
                    c.episodes += 1;
                    c.bad_obs += bad(&fin[k * d..(k + 1) * d]);
                }
            }
        }
    }
    c
}

fn main() {
    let mut args = std::env::args().skip(1);
    let total: u64 = args
        .next()
        .map_or(100_000_000, |s| s.parse().expect("STEPS"));
    let max_s: f64 = args
        .next()
        .map_or(f64::INFINITY, |s| s.parse().expect("MAX_SECONDS"));
    let start = Instant::now();
    let cfgs = configs();
    let share = total / cfgs.len() as u64;
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    let mut sum = Counts::default();
    for (k, (name, cfg)) in cfgs.into_iter().enumerate() {
        // Each source gets its share of what time is left.
        let left = max_s - start.elapsed().as_secs_f64();
        let slot = left / (4 - k) as f64;
        let deadline = Instant::now() + std::time::Duration::from_secs_f64(slot.clamp(0.0, 1e9));
        let t0 = Instant::now();
        let c = soak(cfg, share, deadline, &mut rng);
        let secs = t0.elapsed().as_secs_f64();
        println!(
            "{name}: {} env steps, {} episodes, {} bad observation values, {} bad rewards/terms, \
             {} step errors, {secs:.0} s ({:.0} env steps/s)",
            c.steps,
            c.episodes,
            c.bad_obs,
            c.bad_rewards,
            c.errors,
            c.steps as f64 / secs
        );
        sum.steps += c.steps;
        sum.episodes += c.episodes;
        sum.bad_obs += c.bad_obs;
        sum.bad_rewards += c.bad_rewards;
        sum.errors += c.errors;
    }
    let secs = start.elapsed().as_secs_f64();
    println!(
        "total: {} env steps, {} episodes, {} bad observation values, {} bad rewards/terms, \
         {} step errors, {secs:.0} s ({:.0} env steps/s, one thread)",
        sum.steps,
        sum.episodes,
        sum.bad_obs,
        sum.bad_rewards,
        sum.errors,
        sum.steps as f64 / secs
    );
}
