"""The whole neurite: the axoplasm coupled to its growth cone, and what is built on it.

:mod:`.whole` finds the neurite's state from the three stall loads by the meta-model or the
full steady route, :mod:`.dynamics` runs the coupled time-dependent problem, :mod:`.compare`
sets the routes against each other, :mod:`.towing` applies a tip force and :mod:`.trends`
checks the paper's experimental trends.
"""
