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

/// Where two result files first differ: the first evaluation whose numbers
/// differ, else the first differing top-level field.
fn first_difference(got: &[u8], want: &[u8]) -> String {
    let (got, want): (serde_json::Value, serde_json::Value) = (serde_json::from_slice(got).unwrap(), serde_json::from_slice(want).unwrap());
    if let (Some(g), Some(w)) = (got["curve"].as_array(), want["curve"].as_array())
        && let Some((g, w)) = g.iter().zip(w).find(|(g, w)| g != w)
    {
        return format!("evaluation at step {}: return {} against {}", w["step"], g["return_mean"], w["return_mean"]);
    }
    let fields = want.as_object().unwrap();
    let field = fields.keys().find(|k| got.get(k.as_str()) != want.get(k.as_str()));
    format!("field {}", field.map_or("(formatting)", String::as_str))
}

#[test]
fn golden_runs_give_the_committed_bytes_on_every_kernel_path() {
    let committed_dir = golden_dir().join("results/golden");
    let committed = result_files(&committed_dir);
    assert_eq!(committed.len(), 4, "the four golden runs are committed");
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
                failures.push(format!("{label}: {name} differs from the committed file at its {}", first_difference(&ours[name], want)));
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
