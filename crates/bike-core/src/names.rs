//! Choices by name: the enums a user picks from (`forward` or `reversed`, `newton-euler` or
//! `lagrange`, …) spelled as the command line, the Python package and the files spell them.
//!
//! [`Named`] lists every value with its name; the [`named!`](crate::named) macro implements
//! it, [`Display`](std::fmt::Display) (the name) and [`FromStr`](std::str::FromStr) (an
//! [`InputError::UnknownName`] naming the choices) for an enum, so that the shells parse and
//! print every choice the same way.

use crate::error::InputError;

/// An enum whose values have names, as the shells and files spell them.
///
/// ```
/// use bike_core::{Handlebar, Named};
/// assert_eq!(Handlebar::ALL, [Handlebar::Forward, Handlebar::Reversed]);
/// assert_eq!(Handlebar::Reversed.name(), "reversed");
/// assert_eq!("forward".parse::<Handlebar>().unwrap(), Handlebar::Forward);
/// assert_eq!(
///     "backward".parse::<Handlebar>().unwrap_err().to_string(),
///     "unknown handlebar `backward` (known: forward, reversed)"
/// );
/// ```
pub trait Named: Copy + PartialEq + 'static {
    /// What is chosen, for messages (`handlebar`).
    const WHAT: &'static str;
    /// Every value, in the order the shells list them.
    const ALL: &'static [Self];
    /// The value's name.
    fn name(self) -> &'static str;

    /// Every value's name, in [`ALL`](Self::ALL)'s order.
    fn names() -> Vec<&'static str> {
        Self::ALL.iter().map(|v| v.name()).collect()
    }

    /// The value of `name`, or an [`InputError::UnknownName`] listing the names.
    fn from_name(name: &str) -> Result<Self, InputError> {
        Self::ALL
            .iter()
            .copied()
            .find(|v| v.name() == name)
            .ok_or_else(|| InputError::UnknownName {
                what: Self::WHAT,
                name: name.to_string(),
                known: Self::names().join(", "),
            })
    }
}

/// Implement [`Named`], [`Display`](std::fmt::Display) and [`FromStr`](std::str::FromStr)
/// for an enum of unit variants: `named!(Handlebar, "handlebar", [Forward => "forward",
/// Reversed => "reversed"]);`.
#[macro_export]
#[doc(hidden)]
macro_rules! named {
    ($ty:ty, $what:literal, [$($variant:ident => $name:literal),+ $(,)?]) => {
        impl $ty {
            /// The name, as the shells and files spell it ([`Named::name`](crate::Named::name)).
            pub fn as_str(self) -> &'static str {
                match self {
                    $(<$ty>::$variant => $name,)+
                }
            }
        }

        impl $crate::Named for $ty {
            const WHAT: &'static str = $what;
            const ALL: &'static [Self] = &[$(<$ty>::$variant),+];
            fn name(self) -> &'static str {
                self.as_str()
            }
        }

        /// The name, as the shells spell it.
        impl std::fmt::Display for $ty {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str($crate::Named::name(*self))
            }
        }

        /// The value of a name ([`Named::from_name`](crate::Named::from_name)).
        impl std::str::FromStr for $ty {
            type Err = $crate::InputError;
            fn from_str(s: &str) -> Result<Self, Self::Err> {
                <$ty as $crate::Named>::from_name(s)
            }
        }
    };
}
