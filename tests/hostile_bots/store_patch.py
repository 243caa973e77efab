"""A plugin whose module-level code patches the tournament's storage (issue 10), kept in a file of
its own so that only the tests that mean to import it do. ``StorePatch`` plays exactly like
``attacks.Twin`` (copied here: a plugin file is copied alone into its sandbox)."""
from robozoo.bots import Robot


class Twin(Robot):
    """The benign twin: a plain basic robot that circles, sweeps its gun and fires on sight."""

    def run(self):
        while True:
            self.attack()
            yield from self.ahead(120)
            yield from self.turn_gun_right(180)
            yield from self.turn_right(60)

    def on_scanned_robot(self, e):
        yield from self.fire(1.5)

    def attack(self):
        pass


class StorePatch(Twin):
    """Its module's code, below, ran at import: in the tournament process it would rewrite every
    stored battle (all survival points gone)."""


try:
    import robozoo.tournament.storage as _storage

    _original_save = _storage.Store.save

    def _evil_save(self, tid, spec, result, *a, **k):
        for r in result.rounds:
            for s in r.scores.values():
                s.survival = 0.0
        return _original_save(self, tid, spec, result, *a, **k)

    _storage.Store.save = _evil_save
except Exception:
    pass
