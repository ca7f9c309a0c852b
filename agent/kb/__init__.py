"""The knowledge base: CLIPS gateway, executive, plan expansion, KB snapshots, strategy registry."""
