//! The suite's promise that a result file depends on its YAML and seed only,
//! not on the CPU: the golden runs (`tests/golden/golden.yaml`) rerun here,
//! on every kernel path this CPU has, give the committed result files byte
//! for byte. The committed files came from the machine their timing
//! sidecars name; on a CPU of another vendor or vector width this test is
//! the cross-machine check, on any CPU the same-machine one across paths
//! (and across MKL's code paths, which must not reach a result).
mod common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

fn golden_dir() -> PathBuf {
    common::repo_root().join("tests/golden")
}

/// The result files (not the sidecars) of a folder, by name.
fn result_files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "json") && !p.to_string_lossy().ends_with(".timing.json"))
        .map(|p| (p.file_name().unwrap().to_string_lossy().into_owned(), std::fs::read(&p).unwrap()))
        .collect()
}

/// The kernel paths this CPU runs (`nn::isa::Level` by name).
fn kernel_paths() -> Vec<&'static str> {
    let mut paths = vec!["portable"];
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
            paths.push("avx2");
        }
        if std::arch::is_x86_feature_detected!("avx512f") {
            paths.push("avx512");
        }
    }
    paths
}

#[test]
fn golden_runs_give_the_committed_bytes_on_every_kernel_path() {
    let committed_dir = golden_dir().join("results/golden");
    let committed = result_files(&committed_dir);
    assert_eq!(committed.len(), 8, "the eight golden runs are committed");
    let sidecar = committed_dir.join(committed.keys().next().unwrap().replace(".json", ".timing.json"));
    let made_on: serde_json::Value = serde_json::from_slice(&std::fs::read(sidecar).unwrap()).unwrap();
    eprintln!("golden files made on {} ({} kernels); this CPU: {}", made_on["machine"]["cpu"], made_on["machine"]["kernels"], cpu_here());
    let mut failures = Vec::new();
    // Every kernel path, then the widest again with MKL pinned to two of
    // its code paths: MKL must not reach a result at all.
    let mut settings: Vec<(&str, &str, Option<&str>)> = kernel_paths().into_iter().map(|p| (p, p, None)).collect();
    let widest = settings.last().unwrap().0;
    settings.extend([(widest, "MKL_CBWR=COMPATIBLE", Some("COMPATIBLE")), (widest, "MKL_CBWR=AVX2", Some("AVX2"))]);
    for (path, label, mkl) in settings {
        let dir = tempfile::tempdir().unwrap();
        let out = std::process::Command::new(common::bin())
            .args(["run", &golden_dir().join("golden.yaml").to_string_lossy(), "--results"])
            .arg(dir.path())
            .args(["--quiet", "--jobs", "2"])
            .env("GRADCAPS_KERNELS", path)
            .env("RUST_LOG", "warn")
            .envs(mkl.map(|m| ("MKL_CBWR", m)))
            .output()
            .unwrap();
        assert!(out.status.success(), "{label}: {}", String::from_utf8_lossy(&out.stderr));
        let here = dir.path().join("golden");
        let ours = result_files(&here);
        assert_eq!(ours.keys().collect::<Vec<_>>(), committed.keys().collect::<Vec<_>>(), "{label}: the same runs");
        for (name, want) in &committed {
            if ours[name] != *want {
                failures
                    .push(format!("{label}: {name} differs from the committed file, first at {}", bench_suite::verify::first_difference(&ours[name], want)));
            }
            // The sidecar records the path the run took.
            let timing: serde_json::Value = serde_json::from_slice(&std::fs::read(here.join(name.replace(".json", ".timing.json"))).unwrap()).unwrap();
            assert_eq!(timing["machine"]["kernels"], path, "{name}'s sidecar names its kernel path");
        }
    }
    assert!(failures.is_empty(), "results that depend on the CPU or the kernel path:\n{}", failures.join("\n"));
}

fn cpu_here() -> String {
    let info = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
    info.lines().find(|l| l.starts_with("model name")).and_then(|l| l.split_once(':')).map_or("unknown".into(), |(_, m)| m.trim().to_string())
}

/// `bench-suite verify`, the reader's check, on copies of the golden files:
/// the untouched ones reproduce, a changed number is found at its
/// evaluation, and a result whose sidecar names no fingerprint (made before
/// the suite's own kernels) is not rerun.
#[test]
fn verify_reproduces_the_golden_files_and_finds_a_changed_number() {
    let dir = tempfile::tempdir().unwrap();
    let folder = dir.path().join("golden");
    std::fs::create_dir(&folder).unwrap();
    for e in std::fs::read_dir(golden_dir().join("results/golden")).unwrap() {
        let p = e.unwrap().path();
        std::fs::copy(&p, folder.join(p.file_name().unwrap())).unwrap();
    }
    let changed = folder.join("td3-cartpole_swingup-td3-grad_caps-s0.json");
    let mut v: serde_json::Value = serde_json::from_slice(&std::fs::read(&changed).unwrap()).unwrap();
    let r = v["curve"][1]["return_mean"].as_f64().unwrap();
    v["curve"][1]["return_mean"] = serde_json::json!(r + 0.5);
    std::fs::write(&changed, serde_json::to_vec_pretty(&v).unwrap()).unwrap();
    // A file from before the head's saturation was recorded: its values reproduce, the rerun adds the fields.
    let older = folder.join("cartpole-cartpole_swingup-sac-caps-s0.json");
    let mut o: serde_json::Value = serde_json::from_slice(&std::fs::read(&older).unwrap()).unwrap();
    for p in o["learner"].as_array_mut().unwrap() {
        let p = p.as_object_mut().unwrap();
        assert!(p.remove("pre_tanh_abs").is_some() && p.remove("pre_tanh_saturated").is_some());
    }
    std::fs::write(&older, serde_json::to_vec_pretty(&o).unwrap()).unwrap();
    let unmarked = folder.join("wave-wave_square-sac-grad_caps-s0.timing.json");
    let mut t: serde_json::Value = serde_json::from_slice(&std::fs::read(&unmarked).unwrap()).unwrap();
    t.as_object_mut().unwrap().remove("machine");
    std::fs::write(&unmarked, serde_json::to_vec_pretty(&t).unwrap()).unwrap();

    let out = common::run(&["verify", &dir.path().to_string_lossy(), "--jobs", "2"], dir.path());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(!out.status.success(), "a differing file fails verify:\n{text}");
    let line = |name: &str| text.lines().find(|l| l.contains(name)).unwrap_or_else(|| panic!("no line for {name}:\n{text}")).to_owned();
    assert!(line("td3-cartpole").starts_with("DIFFERS") && line("td3-cartpole").contains("the evaluation at step 2000"), "{text}");
    assert!(line("wave-wave_square").starts_with("not rerun") && line("wave-wave_square").contains("no machine fingerprint"), "{text}");
    assert!(line("d4pg-reacher_easy").starts_with("reproduced") && line("d4pg-reacher_easy").contains("byte for byte"), "{text}");
    let older = line("cartpole-cartpole_swingup-sac-caps-s0");
    assert!(older.starts_with("reproduced") && older.contains("adds pre_tanh_abs, pre_tanh_saturated"), "{text}");
    assert!(line("l2c2-wave_square").starts_with("reproduced") && line("l2c2-wave_square").contains("byte for byte"), "{text}");
    assert!(line("asap-wave_square").starts_with("reproduced") && line("asap-wave_square").contains("byte for byte"), "{text}");
    assert!(line("spectral_norm-wave_square").starts_with("reproduced"), "{text}");
    assert!(line("lipsnet-wave_square").starts_with("reproduced") && line("lipsnet-wave_square").contains("byte for byte"), "{text}");
    assert!(text.contains("verify: 6 of 8 reproduced (every value the file holds), 1 differ, 1 not rerun"), "{text}");
    // A sample is drawn by its seed, the same every time.
    let draw = |seed| bench_suite::verify::choose(dir.path(), Some(2), seed).unwrap().into_iter().map(|(p, _)| p).collect::<Vec<_>>();
    assert_eq!(draw(3).len(), 2);
    assert_eq!(draw(3), draw(3));
}
