//! Shared build script: bakes the run-time search path of the native libraries
//! (libtorch from the `torch` wheel, libmujoco from the `mujoco` wheel) into
//! every binary, test and bench of the package, so nothing needs
//! `LD_LIBRARY_PATH`. Both packages that link libtorch use this one file.
fn main() {
    println!("cargo::rerun-if-env-changed=LIBTORCH");
    println!("cargo::rerun-if-env-changed=MUJOCO_DYNAMIC_LINK_DIR");
    // torch-sys exports the folder it linked against (`links = "tch"`).
    let torch_lib = std::env::var("DEP_TCH_LIBTORCH_LIB").ok().or_else(|| std::env::var("LIBTORCH").ok().map(|root| format!("{root}/lib")));
    if let Some(dir) = torch_lib {
        println!("cargo::rustc-link-arg=-Wl,-rpath,{dir}");
    }
    if let Ok(dir) = std::env::var("MUJOCO_DYNAMIC_LINK_DIR") {
        println!("cargo::rustc-link-arg=-Wl,-rpath,{dir}");
    }
}
