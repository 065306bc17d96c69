//! Stack high-water mark. cortex-m-rt (feature `paint-stack`) fills the whole stack
//! region with `0xCCCC_CCCC` before `main`; the words still holding the pattern at
//! the end of the run were never touched.

/// Bytes reserved for the stack (from the end of static RAM to the top of RAM).
pub fn size() -> u32 {
    cortex_m_stack::stack_size()
}

/// Deepest stack use so far (bytes): the stack size less the untouched words at its
/// bottom.
pub fn high_water() -> u32 {
    size().saturating_sub(cortex_m_stack::stack_painted())
}
