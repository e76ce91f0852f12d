//! The settings table's own checks: every field one row, defaults that keep their rules and
//! agree with the docs, the learner's rows, the overrides.

use super::*;

#[test]
fn the_agent_defaults_are_the_run_defaults() {
    assert_eq!(RunConfig::default().rac_config(), RacConfig::default());
}

#[test]
fn the_learner_rows_are_the_learners_settings() {
    let learner = serde_json::to_value(RacConfig::default()).unwrap();
    let mut fields: Vec<&str> = learner
        .as_object()
        .unwrap()
        .keys()
        .map(String::as_str)
        .collect();
    let mut rows: Vec<&str> = SETTINGS
        .iter()
        .filter(|s| s.learner)
        .map(|s| s.key)
        .collect();
    fields.sort_unstable();
    rows.sort_unstable();
    assert_eq!(
        fields, rows,
        "every RacConfig field is set by one learner row"
    );
    // Each learner row reaches the learner: a changed value changes its RacConfig.
    let mut run = RunConfig {
        gamma: 0.5,
        tau: 0.25,
        lr: 0.125,
        hidden: vec![3],
        adam_eps: 0.75,
        target_update_interval: 9,
        density_extension: DensityExtension::Raw,
        update_order: UpdateOrder::CriticFirst,
        logit_decay: 0.0625,
        optimizer: PlacementArg::Device,
        sync_every: 11,
        ..RunConfig::default()
    };
    let c = run.rac_config();
    assert_eq!(
        (
            c.gamma,
            c.tau,
            c.lr,
            c.hidden.clone(),
            c.adam_eps,
            c.target_update_interval
        ),
        (0.5, 0.25, 0.125, vec![3], 0.75, 9)
    );
    assert_eq!(c.density_extension, DensityExtension::Raw);
    assert_eq!(c.update_order, UpdateOrder::CriticFirst);
    assert_eq!((c.logit_decay, c.sync_every), (0.0625, 11));
    assert_eq!(c.optimizer, rac_agent::learner::config::Placement::Device);
    run.optimizer = PlacementArg::Auto;
    assert_eq!(
        run.rac_config().optimizer,
        rac_agent::learner::config::Placement::Host,
        "auto is host on flex"
    );
}

#[test]
fn every_default_keeps_its_rule_and_the_docs_show_it() {
    let d = RunConfig::default();
    d.check_rows().expect("the defaults keep their rows' rules");
    let json = serde_json::to_value(&d).unwrap();
    for s in SETTINGS {
        // The shown default is the default, where it is a number or a word.
        match &json[s.key] {
            serde_json::Value::Number(n) => {
                let shown: f64 = s.default.parse().unwrap_or(f64::NAN);
                assert_eq!(shown, n.as_f64().unwrap(), "{}: shown {}", s.key, s.default);
            }
            serde_json::Value::String(v) if !v.is_empty() => {
                assert_eq!(s.default, v, "{}", s.key)
            }
            _ => {}
        }
    }
}

#[test]
fn a_value_that_breaks_its_rule_is_named_with_its_flag() {
    let cases: Vec<(RunConfig, &str)> = vec![
        (
            RunConfig {
                tau: 0.0,
                ..RunConfig::default()
            },
            "tau must be in (0, 1] (got 0.0): set --tau",
        ),
        (
            RunConfig {
                gamma: 1.5,
                ..RunConfig::default()
            },
            "gamma must be in [0, 1]",
        ),
        (
            RunConfig {
                lr: f64::NAN,
                ..RunConfig::default()
            },
            "lr must be a finite number > 0 (got NaN)",
        ),
        (
            RunConfig {
                hidden: vec![],
                ..RunConfig::default()
            },
            "hidden must be one or more layer sizes >= 1",
        ),
        (
            RunConfig {
                train_freq: 0,
                ..RunConfig::default()
            },
            "train_freq must be at least 1 (got 0): set --train-freq",
        ),
        (
            RunConfig {
                lambda_target: Some(f64::INFINITY),
                ..RunConfig::default()
            },
            "lambda_target must be a finite number",
        ),
        (
            RunConfig {
                stop_return: Some(f64::NAN),
                ..RunConfig::default()
            },
            "stop_return must be a number (not NaN)",
        ),
        (
            RunConfig {
                logit_decay: -1.0,
                ..RunConfig::default()
            },
            "logit_decay must be a finite number >= 0",
        ),
    ];
    for (c, want) in cases {
        let msg = c.check_rows().unwrap_err().to_string();
        assert!(msg.contains(want), "want {want:?} in {msg}");
    }
    let fine = RunConfig {
        stop_return: Some(f64::INFINITY),
        ..RunConfig::default()
    };
    fine.check_rows().unwrap();
}

#[test]
fn every_field_has_one_row_and_the_table_lists_it() {
    let json = serde_json::to_value(RunConfig::default()).unwrap();
    let fields: Vec<&String> = json.as_object().unwrap().keys().collect();
    assert_eq!(fields.len(), SETTINGS.len());
    let table = markdown_table();
    for s in SETTINGS {
        assert!(table.contains(&format!("| `{}` |", s.key)), "{}", s.key);
        assert!(!s.doc.trim().is_empty(), "{} has no doc line", s.key);
    }
}

#[test]
fn overrides_set_values_and_name_bad_keys() {
    let mut c = RunConfig::default();
    c.apply_overrides(&[
        "total_steps=20000".into(),
        "reg=tsallis".into(),
        "lambda=auto".into(),
        "hidden=[64, 64]".into(),
        "stop_return=-150.5".into(),
    ])
    .unwrap();
    assert_eq!(c.total_steps, 20000);
    assert_eq!(c.reg, "tsallis");
    assert_eq!(c.lambda.fixed().unwrap(), None);
    assert_eq!(c.hidden, vec![64, 64]);
    assert_eq!(c.stop_return, Some(-150.5));
    let msg = format!(
        "{:#}",
        c.apply_overrides(&["lamda=0.1".into()]).unwrap_err()
    );
    assert!(
        msg.contains("`lamda` is not a setting") && msg.contains("lambda"),
        "{msg}"
    );
    let msg = format!(
        "{:#}",
        c.apply_overrides(&["total_steps=lots".into()]).unwrap_err()
    );
    assert!(msg.contains("--set total_steps=lots"), "{msg}");
    // A float for an integer setting: the error names the override and the kind of value.
    let msg = format!(
        "{:#}",
        c.apply_overrides(&["seed=1".into(), "total_steps=1e5".into()])
            .unwrap_err()
    );
    assert!(
        msg.starts_with("--set total_steps=1e5: ") && msg.contains("its default, 1000000"),
        "{msg}"
    );
    let msg = format!(
        "{:#}",
        c.apply_overrides(&["total_steps".into()]).unwrap_err()
    );
    assert!(msg.contains("want KEY=VALUE"), "{msg}");
}
