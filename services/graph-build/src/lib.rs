//! graph-build service: ICS, dominance graph, artifact
