// Link the FMU with `-z nodelete`: an importer's dlclose then never unmaps code that a
// thread-local destructor or a late callback might still reach.
fn main() {
    println!("cargo:rustc-cdylib-link-arg=-Wl,-z,nodelete");
}
