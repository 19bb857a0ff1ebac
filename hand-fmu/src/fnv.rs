//! The 64-bit FNV-1a hash that names an FMU: its GUID / instantiation
//! token and the identity its saved states carry.

/// FNV-1a's 64-bit offset basis.
pub(crate) const FNV_BASIS: u64 = 0xcbf2_9ce4_8422_2325;

/// The 64-bit FNV-1a hash of `text` from offset basis `basis`:
/// h ← (h ⊕ byte) · 0x100000001b3 over the bytes.
pub(crate) fn fnv1a(text: &str, basis: u64) -> u64 {
    text.bytes().fold(basis, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}
