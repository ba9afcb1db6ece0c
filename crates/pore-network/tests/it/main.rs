//! Integration tests of pore-network: network validation and file format, invasion invariants,
//! the fast invasion against the direct rule, viscous drainage, hydrate dissociation.

mod dissociation;
mod drainage;
mod invasion_invariants;
mod invasion_reference;
mod issue_parallel_throats;
mod network_validation;
