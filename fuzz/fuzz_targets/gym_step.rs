//! The env's step with arbitrary configs and action sequences. The input is a JSON env config, a
//! NUL byte, an 8-byte reset seed, then actions as little-endian f32 (any bits: NaN and infinities
//! too), at most 200 decision steps. Every step either is refused with an error or gives a finite
//! reward and an observation inside its declared bounds.
#![no_main]

use colregs_env::gym::{EnvConfig, GymEnv};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some(nul) = data.iter().position(|&b| b == 0) else {
        return;
    };
    let Ok(text) = std::str::from_utf8(&data[..nul]) else {
        return;
    };
    let Ok(cfg) = EnvConfig::from_json(text) else {
        return;
    };
    if cfg.decision_steps > 50 {
        return; // long decisions make slow runs, not new paths
    }
    let Ok(mut env) = GymEnv::new(cfg) else {
        return;
    };
    let rest = &data[nul + 1..];
    let (seed, actions) = rest.split_at(rest.len().min(8));
    let mut seed_bytes = [0u8; 8];
    seed_bytes[..seed.len()].copy_from_slice(seed);
    let mut obs = vec![0f32; env.obs_dim()];
    let (low, high) = (env.obs_low(), env.obs_high());
    if env
        .reset(Some(u64::from_le_bytes(seed_bytes)), None, &mut obs)
        .is_err()
    {
        return;
    }
    let n = env.action_dim();
    let values: Vec<f64> = actions
        .chunks_exact(4)
        .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]) as f64)
        .collect();
    for action in values.chunks_exact(n).take(200) {
        let Ok(out) = env.step(action, &mut obs) else {
            continue;
        };
        assert!(
            out.reward.is_finite(),
            "a non-finite reward {} after {action:?}",
            out.reward
        );
        for (i, o) in obs.iter().enumerate() {
            assert!(
                o.is_finite() && *o >= low[i] && *o <= high[i],
                "observation {i} = {o} outside [{}, {}]",
                low[i],
                high[i]
            );
        }
        if (out.terminated || out.truncated) && env.reset(None, None, &mut obs).is_err() {
            return;
        }
    }
});
