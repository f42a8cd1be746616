//! Shared build script of the two packages that link native libraries. It bakes in
//! the run-time search path of the native libraries (libtorch from the
//! `torch` wheel, libmujoco from the `mujoco` wheel), so nothing needs
//! `LD_LIBRARY_PATH`, and two facts of a run's fingerprint: libtorch's
//! version (`GRADCAPS_LIBTORCH_VERSION`) and the commit the suite was built
//! from (`GRADCAPS_COMMIT`).
use std::path::{Path, PathBuf};
use std::process::Command;

fn main() {
    println!("cargo::rerun-if-env-changed=LIBTORCH");
    println!("cargo::rerun-if-env-changed=MUJOCO_DYNAMIC_LINK_DIR");
    // `LIBTORCH` is set for every build by .cargo/config.toml (`make setup` fills it).
    let torch_lib = std::env::var("LIBTORCH").ok().map(|root| format!("{root}/lib"));
    if let Some(dir) = &torch_lib {
        println!("cargo::rustc-link-arg=-Wl,-rpath,{dir}");
        if let Some(version) = libtorch_version(Path::new(dir)) {
            println!("cargo::rustc-env=GRADCAPS_LIBTORCH_VERSION={version}");
        }
    }
    if let Ok(dir) = std::env::var("MUJOCO_DYNAMIC_LINK_DIR") {
        println!("cargo::rustc-link-arg=-Wl,-rpath,{dir}");
    }
    if let Some(commit) = commit() {
        println!("cargo::rustc-env=GRADCAPS_COMMIT={commit}");
    }
}

/// `TORCH_VERSION` of the headers beside `lib` (`include/torch/headeronly/version.h`).
fn libtorch_version(lib: &Path) -> Option<String> {
    let file = lib.parent()?.join("include/torch/headeronly/version.h");
    println!("cargo::rerun-if-changed={}", file.display());
    let text = std::fs::read_to_string(file).ok()?;
    let after = text.split("#define TORCH_VERSION ").nth(1)?;
    Some(after.split('"').nth(1)?.to_string())
}

/// The commit HEAD names, rebuilt when HEAD moves (a commit, a checkout).
fn commit() -> Option<String> {
    let git = |args: &[&str]| {
        let out = Command::new("git").args(args).output().ok()?;
        out.status.success().then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
    };
    let git_dir = PathBuf::from(git(&["rev-parse", "--absolute-git-dir"])?);
    let head = git_dir.join("HEAD");
    println!("cargo::rerun-if-changed={}", head.display());
    if let Some(reference) = std::fs::read_to_string(&head).ok()?.strip_prefix("ref: ") {
        for file in [git_dir.join(reference.trim()), git_dir.join("packed-refs")] {
            if file.exists() {
                println!("cargo::rerun-if-changed={}", file.display());
            }
        }
    }
    git(&["rev-parse", "HEAD"])
}
