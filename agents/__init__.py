"""Learning agents for robozoo; each trained policy is exposed to the arena as an ordinary bot."""
