//! What a collider of a [`crate::SimWorld`] stands for (the table, an
//! object, a part of a hand), packed into its rapier user data.

/// Which part of a hand a collider belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct HandPart {
    /// The hand (its index in the world).
    pub hand: usize,
    /// The model joint whose body it is, `None` for the palm.
    pub joint: Option<usize>,
    /// The finger the body belongs to, `None` for the palm.
    pub finger: Option<usize>,
}

/// What a collider stands for, kept in its user data.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum ColliderRole {
    Table,
    Object(usize),
    Hand(HandPart),
}

impl ColliderRole {
    /// The role packed into a collider's 128-bit user data: a tag in the
    /// top byte, then the hand, joint + 1 and finger + 1 in 32-bit fields.
    pub(crate) fn encode(self) -> u128 {
        match self {
            Self::Table => 1 << 120,
            Self::Object(i) => (2 << 120) | i as u128,
            Self::Hand(part) => {
                let field = |v: Option<usize>| v.map_or(0, |v| v as u128 + 1);
                (3 << 120)
                    | ((part.hand as u128) << 64)
                    | (field(part.joint) << 32)
                    | field(part.finger)
            }
        }
    }

    /// The role of a collider's user data; `None` for a collider that is
    /// none of ours.
    pub(crate) fn decode(data: u128) -> Option<Self> {
        let field = |v: u128| (v as u32 as usize).checked_sub(1);
        match data >> 120 {
            1 => Some(Self::Table),
            2 => Some(Self::Object(data as u32 as usize)),
            3 => Some(Self::Hand(HandPart {
                hand: (data >> 64) as u32 as usize,
                joint: field(data >> 32),
                finger: field(data),
            })),
            _ => None,
        }
    }
}
