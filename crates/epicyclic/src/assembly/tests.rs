//! Assembly tests.
