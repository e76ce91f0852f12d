//! The tabular MDP's JSON form, its validation, and the generators of Appendix H.1.

use rac_core::tabular::{
    gridworld, gridworld_state, random_mdp, MdpError, RandomMdpConfig, TabularMdp,
};

#[test]
fn json_round_trips_exactly() {
    let mdp = random_mdp(
        RandomMdpConfig {
            n_states: 7,
            n_actions: 3,
            ..Default::default()
        },
        5,
    );
    let back = TabularMdp::from_json(&mdp.to_json()).unwrap();
    assert_eq!(mdp, back);
}

#[test]
fn bad_files_give_the_documented_errors() {
    let ok_p = "[[[1.0, 0.0], [0.5, 0.5]], [[0.0, 1.0], [1.0, 0.0]]]";
    let ok_r = "[[0.0, 1.0], [1.0, 0.0]]";
    let file = |g: &str, p: &str, r: &str| {
        format!(r#"{{"gamma": {g}, "transitions": {p}, "rewards": {r}}}"#)
    };
    assert!(TabularMdp::from_json(&file("0.9", ok_p, ok_r)).is_ok());
    // Large rewards that stay within the limit are an MDP like any other.
    assert!(TabularMdp::from_json(&file("0.9", ok_p, "[[0.0, 1e298], [1.0, 0.0]]")).is_ok());
    /// (JSON, which error it must give, a word the message must contain)
    type Case<'a> = (String, fn(&MdpError) -> bool, &'a str);
    let cases: Vec<Case> = vec![
        (
            file("1.0", ok_p, ok_r),
            |e| matches!(e, MdpError::Gamma(_)),
            "gamma must be in [0, 1)",
        ),
        (
            file("-0.1", ok_p, ok_r),
            |e| matches!(e, MdpError::Gamma(_)),
            "gamma",
        ),
        (
            file(
                "0.9",
                "[[[0.9, 0.0], [0.5, 0.5]], [[0.0, 1.0], [1.0, 0.0]]]",
                ok_r,
            ),
            |e| matches!(e, MdpError::RowSum { s: 0, a: 0, .. }),
            "sums to 0.9",
        ),
        (
            file(
                "0.9",
                "[[[1.5, -0.5], [0.5, 0.5]], [[0.0, 1.0], [1.0, 0.0]]]",
                ok_r,
            ),
            |e| {
                matches!(
                    e,
                    MdpError::BadProbability {
                        s: 0,
                        a: 0,
                        next: 1,
                        ..
                    }
                )
            },
            "negative",
        ),
        (
            file(
                "0.9",
                "[[[1.0, 0.0, 0.0], [0.5, 0.5]], [[0.0, 1.0], [1.0, 0.0]]]",
                ok_r,
            ),
            |e| matches!(e, MdpError::Ragged { .. }),
            "transitions[0][0]",
        ),
        (
            file("0.9", "[[[1.0, 0.0]], [[0.0, 1.0], [1.0, 0.0]]]", ok_r),
            |e| matches!(e, MdpError::Ragged { .. }),
            "transitions[1] has length 2",
        ),
        (
            file("0.9", ok_p, "[[0.0, 1.0]]"),
            |e| matches!(e, MdpError::Ragged { .. }),
            "rewards",
        ),
        (
            file("0.9", ok_p, "[[0.0, 1.0], [1.0]]"),
            |e| matches!(e, MdpError::Ragged { .. }),
            "rewards[1]",
        ),
        (
            file("0.9", "[]", "[]"),
            |e| matches!(e, MdpError::Empty),
            "no states",
        ),
        (
            "{\"gamma\": 0.9}".into(),
            |e| matches!(e, MdpError::Json(_)),
            "missing field",
        ),
        (
            "not json".into(),
            |e| matches!(e, MdpError::Json(_)),
            "not valid JSON",
        ),
        (
            format!(r#"{{"gamma": 0.9, "transitions": {ok_p}, "rewards": {ok_r}, "extra": 1}}"#),
            |e| matches!(e, MdpError::Json(_)),
            "unknown field",
        ),
        (
            file("0.9", ok_p, "[[0.0, 1e300], [1.0, 0.0]]"),
            |e| matches!(e, MdpError::ValueOverflow { .. }),
            "scale the rewards down",
        ),
        (
            file("0.999999", ok_p, "[[0.0, -1e295], [1.0, 0.0]]"),
            |e| matches!(e, MdpError::ValueOverflow { .. }),
            "values up to 1.000e301",
        ),
    ];
    for (text, is_kind, needle) in cases {
        let err = TabularMdp::from_json(&text).unwrap_err();
        assert!(is_kind(&err), "{text}: {err:?}");
        assert!(err.to_string().contains(needle), "{text}: {err}");
    }
}

#[test]
fn random_mdp_follows_appendix_h1() {
    let mdp = random_mdp(RandomMdpConfig::default(), 0);
    assert_eq!(
        (mdp.n_states(), mdp.n_actions(), mdp.gamma()),
        (50, 10, 0.99)
    );
    let mut nonzero = 0;
    for s in 0..50 {
        for a in 0..10 {
            let row = mdp.p(s, a);
            assert!((row.iter().sum::<f64>() - 1.0).abs() < 1e-12);
            assert!(row.iter().any(|p| *p > 0.0));
            nonzero += row.iter().filter(|p| **p > 0.0).count();
            assert!((0.0..=1.0).contains(&mdp.r(s, a)));
        }
    }
    // 5% of 25000 entries are kept (plus the rows that would have been empty): 1250 +- 4 sd.
    let frac = nonzero as f64 / 25000.0;
    assert!((0.045..0.065).contains(&frac), "nonzero fraction {frac}");
    assert_eq!(mdp, random_mdp(RandomMdpConfig::default(), 0), "seeded");
    assert_ne!(mdp, random_mdp(RandomMdpConfig::default(), 1));
}

#[test]
fn gridworld_walls_and_corners() {
    let n = 5;
    let mdp = gridworld(n, 0.99);
    assert_eq!((mdp.n_states(), mdp.n_actions()), (81, 4));
    let at = |x, y| gridworld_state(n, x, y);
    let next = |s: usize, a: usize| mdp.p(s, a).iter().position(|p| *p == 1.0).unwrap();
    // left, right, up, down from the origin.
    assert_eq!(next(at(0, 0), 0), at(0, -1));
    assert_eq!(next(at(0, 0), 1), at(0, 1));
    assert_eq!(next(at(0, 0), 2), at(-1, 0));
    assert_eq!(next(at(0, 0), 3), at(1, 0));
    // a wall keeps the agent in place, reward 0.
    assert_eq!(next(at(0, 4), 1), at(0, 4));
    assert_eq!(mdp.r(at(0, 4), 1), 0.0);
    // entering a corner pays 1; a corner returns to the origin with reward 0.
    assert_eq!(next(at(3, 4), 3), at(4, 4));
    assert_eq!(mdp.r(at(3, 4), 3), 1.0);
    assert_eq!(mdp.r(at(4, 3), 1), 1.0);
    for a in 0..4 {
        assert_eq!(next(at(4, 4), a), at(0, 0));
        assert_eq!(mdp.r(at(-4, 4), a), 0.0);
    }
    let paying: usize = (0..81)
        .map(|s| (0..4).filter(|a| mdp.r(s, *a) == 1.0).count())
        .sum();
    assert_eq!(paying, 8, "two moves enter each of the four corners");
}
