//! Giving freed memory back to the system. The allocator keeps what the
//! program frees for its next allocations; after a large document is
//! closed, that is hundreds of megabytes the server will not need again.

/// Returns the allocator's free memory to the system, where the allocator
/// is glibc's (elsewhere the system's allocator decides alone).
pub fn give_back_freed() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: malloc_trim only releases memory that is free; it touches no
    // allocation in use.
    unsafe {
        libc::malloc_trim(0);
    }
}
