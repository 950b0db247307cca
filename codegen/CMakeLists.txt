# keel-codegen (host only).
