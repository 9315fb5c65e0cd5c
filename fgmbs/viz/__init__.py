"""Pictures: matplotlib figures of studies (rerun playback and meshes later). Heavy imports stay inside functions."""
