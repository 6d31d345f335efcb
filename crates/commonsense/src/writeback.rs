//! Starting the disk early: a large index is written in buffers, and asking
//! the kernel to begin writing each one out as soon as it is handed over lets
//! the disk work while the rest of the file is still being encoded, instead
//! of all at once in the closing `fsync`.

use std::fs::File;

/// Asks the kernel to start writing `len` bytes at `offset` of `file` to the
/// disk, without waiting for it. A hint only: the closing `fsync` is what
/// makes the file durable, so a refusal is ignored.
#[cfg(target_os = "linux")]
pub(crate) fn start(file: &File, offset: u64, len: usize) {
    use std::os::fd::AsRawFd;
    let (Ok(offset), Ok(len)) = (i64::try_from(offset), i64::try_from(len)) else {
        return;
    };
    // SAFETY: sync_file_range only reads its integer arguments; the descriptor
    // is open for as long as `file` is borrowed.
    unsafe {
        libc::sync_file_range(file.as_raw_fd(), offset, len, libc::SYNC_FILE_RANGE_WRITE);
    }
}

/// Elsewhere the closing `fsync` does all the writing.
#[cfg(not(target_os = "linux"))]
pub(crate) fn start(_file: &File, _offset: u64, _len: usize) {}
