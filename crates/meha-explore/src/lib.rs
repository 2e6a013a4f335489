//! meha-explore
