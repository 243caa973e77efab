"""Robocode's sample bots, each a module written as Robocode's own sample is: ``corners``,
``crazy``, ``fire``, ``myfirstrobot``, ``ramfire``, ``sittingduck``, ``spinbot``, ``target``,
``tracker``, ``trackfire``, ``velocirobot`` and ``walls``. ``robozoo.bots.table`` registers them."""
