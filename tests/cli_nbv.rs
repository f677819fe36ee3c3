//! End-to-end runs of `vantage nbv` and `vantage nbv-figures`.

use std::process::Command;

fn vantage(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_vantage"))
        .args(args)
        .output()
        .expect("the vantage binary runs")
}

fn json(out: &std::process::Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("stdout is JSON")
}

#[test]
fn one_corner_is_the_tangent_of_eq_3_1() {
    let out = vantage(&[
        "nbv", "--pose", "0,0,90", "--corner", "0,5,left", "--r", "3",
    ]);
    let v = json(&out);
    assert_eq!(v["case"], "one_corner");
    // cos(γ − θ) = r/R = 0.6 with γ = 90°, wall on the left: θ = 90° − 53.13°.
    let theta = v["theta_world_deg"].as_f64().unwrap();
    assert!((theta - (90.0 - 0.6f64.acos().to_degrees())).abs() < 1e-9);
    assert!((v["theta_relative_deg"].as_f64().unwrap() - (theta - 90.0)).abs() < 1e-9);
    let target = v["target"].as_array().unwrap();
    assert!((target[0].as_f64().unwrap() - 2.4).abs() < 1e-9);
    assert!((target[1].as_f64().unwrap() - 1.8).abs() < 1e-9);
    assert!((v["utility"].as_f64().unwrap() - 0.75).abs() < 1e-9);
    assert!(v.get("sigma_theta_deg").is_none());
}

#[test]
fn opening_with_sigma_and_plot() {
    let dir = std::env::temp_dir().join(format!("vantage-cli-nbv-{}", std::process::id()));
    let plot = dir.join("utility.png");
    let out = vantage(&[
        "nbv",
        "--pose",
        "0,0,90",
        "--corner",
        "-2,13",
        "--corner",
        "6,13",
        "--r",
        "2",
        "--sigma-pose",
        "0.03,0.03",
        "--sigma-corner",
        "0,0",
        "--sigma-corner",
        "0.03,0.03",
        "--plot",
        plot.to_str().unwrap(),
    ]);
    let v = json(&out);
    assert_eq!(v["case"], "opening");
    assert_eq!(v["method"], "closed_form");
    let sigma = v["sigma_theta_deg"].as_f64().unwrap();
    assert!(sigma > 0.0 && sigma < 5.0, "{sigma}");
    assert!(
        std::fs::metadata(&plot)
            .map(|m| m.len() > 1000)
            .unwrap_or(false)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn three_corners_are_summed() {
    let out = vantage(&[
        "nbv",
        "--pose",
        "0,0,0",
        "--corner",
        "-2,13",
        "--corner",
        "6,13",
        "--corner",
        "5,-3,right",
        "--r",
        "2",
        "--sigma-pose",
        "0.03,0.03,0.5",
    ]);
    let v = json(&out);
    assert_eq!(v["case"], "n_corners");
    assert_eq!(v["method"], "numeric");
    // The heading error alone contributes 0.5°.
    assert!(v["sigma_theta_deg"].as_f64().unwrap() >= 0.5);
}

#[test]
fn bad_arguments_fail_cleanly() {
    for args in [
        vec!["nbv", "--pose", "0,0", "--corner", "1,1,left", "--r", "1"],
        vec!["nbv", "--pose", "0,0,0", "--corner", "1,1", "--r", "1"],
        vec!["nbv", "--pose", "0,0,0", "--corner", "1,1,up", "--r", "1"],
        vec!["nbv", "--pose", "0,0,0", "--corner", "1,1,left", "--r", "0"],
        vec![
            "nbv", "--pose", "0,0,0", "--corner", "1,1,left", "--r", "nan",
        ],
        vec!["nbv", "--pose", "0,0,0", "--r", "1"],
        vec!["nbv", "--pose", "0,0,0", "--corner", "0,0,left", "--r", "1"],
        vec!["nbv", "--pose", "a,b,c", "--corner", "1,1,left", "--r", "1"],
        vec![
            "nbv", "--pose", "0,0,0", "--corner", "1,1", "--corner", "2,2", "--corner", "3,3",
            "--r", "1",
        ],
        vec![
            "nbv",
            "--pose",
            "0,0,0",
            "--corner",
            "1,1,left",
            "--r",
            "1",
            "--sigma-pose",
            "-1,0",
        ],
    ] {
        let out = vantage(&args);
        assert_eq!(out.status.code(), Some(1), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.starts_with("error: "), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}

#[test]
fn negative_coordinates_parse() {
    let v = json(&vantage(&[
        "nbv",
        "--pose",
        "-1,-2,-90",
        "--corner",
        "-4,-6,right",
        "--r",
        "1",
    ]));
    assert!(v["theta_world_deg"].as_f64().unwrap().is_finite());
}

#[test]
fn figures_command_writes_the_pictures() {
    let dir = std::env::temp_dir().join(format!("vantage-nbv-figures-{}", std::process::id()));
    let out = vantage(&[
        "nbv-figures",
        "--out",
        dir.to_str().unwrap(),
        "--samples",
        "200",
        "--mc-step",
        "2",
        "--map-step",
        "1",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for name in [
        "nbv_fig_3_7.png",
        "nbv_fig_3_7_gain.png",
        "nbv_fig_3_22_theta.png",
        "nbv_fig_3_22_sigma.png",
        "nbv_fig_3_23_sigma.png",
        "nbv_mc_pose.png",
        "nbv_mc_pose_corner.png",
        "nbv_monte_carlo.md",
    ] {
        assert!(dir.join(name).exists(), "{name} missing");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
