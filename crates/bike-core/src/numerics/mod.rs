//! General numerical tools, written for this crate's small dense problems but knowing nothing
//! of bicycles: dense linear solves generic over [`Real`](crate::scalar::Real) scalars
//! ([`linalg`]), scalar root finding on a bracket ([`roots`]), and hot code compiled for the
//! processor's instruction set, chosen at run time ([`isa`]).

pub(crate) mod interior_point;
pub(crate) mod isa;
pub(crate) mod linalg;
pub(crate) mod roots;
