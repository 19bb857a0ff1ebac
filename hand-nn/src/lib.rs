//! Neural estimators for dexterous hands: MLP trained by BFGS, RBF networks
//! with RPCL centres and ROLS weights, EMG features.
