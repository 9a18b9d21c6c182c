//! grasp-enum service: shards of the grasp enumeration
