// The page under web/ is embedded in the binary (include_dir), which cargo
// does not watch: rebuild when a file there changes.
fn main() {
    println!("cargo:rerun-if-changed=../../web");
}
