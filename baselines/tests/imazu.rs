//! The 22 Imazu encounters (`colregs_env::presets::imazu(case, 8.0, 150.0)`: own ship at 8 m/s,
//! targets 2.4 km apart at the start, everyone meeting at the origin after 150 s if nobody acts; the
//! targets hold course and speed). Prints the table of outcomes and minimum distances for every
//! method and preset (`cargo test -p colregs-baselines --release --test imazu -- --nocapture`).

mod common;

use colregs_env::presets::{imazu, IMAZU_CASES};
use colregs_env::sim::Outcome;
use common::*;

const METHODS: [&str; 7] = [
    "los",
    "vo:thesis",
    "vo:improved",
    "sbg:thesis",
    "sbg:improved",
    "sbmpc",
    "sbmpc:improved",
];

#[test]
fn imazu_table() {
    let mut collisions: [Vec<usize>; METHODS.len()] = Default::default();
    let mut timeouts = [0usize; METHODS.len()];
    let mut worst = [f64::INFINITY; METHODS.len()];
    println!("case | {}", METHODS.map(|m| format!("{m:>13}")).join(" | "));
    for case in 1..=IMAZU_CASES {
        let s = imazu(case, 8.0, 150.0).unwrap();
        let mut row = format!("{case:4}");
        for (k, m) in METHODS.iter().enumerate() {
            let ep = run(&s, m);
            let d = min_distance(&ep);
            let tag = match ep.outcome {
                Outcome::Collision => {
                    collisions[k].push(case);
                    "X"
                }
                Outcome::TimeLimit => {
                    timeouts[k] += 1;
                    "T"
                }
                Outcome::Goal => " ",
                Outcome::Grounding => unreachable!("no land in the Imazu cases"),
            };
            worst[k] = worst[k].min(d);
            row += &format!(" | {d:11.1} {tag}");
        }
        println!("{row}");
    }
    println!(
        "coll | {}",
        collisions
            .each_ref()
            .map(|c| format!("{:13}", c.len()))
            .join(" | ")
    );
    println!("time | {}", timeouts.map(|c| format!("{c:13}")).join(" | "));
    println!("min  | {}", worst.map(|d| format!("{d:13.1}")).join(" | "));
    println!("(distances between hull centres [m]; X collision, T time limit)");

    let at = |m: &str| METHODS.iter().position(|x| *x == m).unwrap();
    // docs/thesis-reproduction.md, "Imazu cases": the cases each method collides in, its worst
    // minimum distance [m] (one decimal) and its time limits (none for any method).
    let quoted: [(&str, &[usize], f64); 5] = [
        (
            "los",
            &[
                1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22,
            ],
            3.6,
        ),
        ("vo:thesis", &[], 29.5),
        ("sbg:thesis", &[4, 6, 12, 13, 14, 16, 17], 3.5),
        ("vo:improved", &[], 30.3),
        ("sbg:improved", &[], 12.2),
    ];
    for (m, cases, d_min) in quoted {
        assert_eq!(
            collisions[at(m)],
            cases,
            "{m}: the Imazu cases it collides in"
        );
        assert_eq!(
            (worst[at(m)] * 10.0).round() / 10.0,
            d_min,
            "{m}: worst d_min [m]"
        );
        assert_eq!(timeouts[at(m)], 0, "{m}: time limits");
    }
    // SB-MPC: no collision in any case (docs/thesis-reproduction.md: "Imazu collisions | 0 (-)" for
    // both presets; issue 11's target).
    assert_eq!(collisions[at("sbmpc")], [] as [usize; 0]);
    assert_eq!(collisions[at("sbmpc:improved")], [] as [usize; 0]);
}
