"""The collision model of Güttler et al. (2010): parameters, equations, outcome registry, panel rules.

Modules, in dependency order (each imports only those above it):

* :mod:`~dustmap.model.params` -- every parameter declared once; named sets; loading.
* :mod:`~dustmap.model.physics` -- the paper's equations, one pure function each.
* :mod:`~dustmap.model.regions` -- the mass/velocity limits of Sect. 4 that select rules.
* :mod:`~dustmap.model.collision_types` -- the eight collision types (Fig. 10).
* :mod:`~dustmap.model.products` -- what comes out, one function per outcome label.
* :mod:`~dustmap.model.outcomes` -- the outcome registry (label, colour, products, equations).
* :mod:`~dustmap.model.panels` -- the eight panel rule tables of Sect. 4.
* :mod:`~dustmap.model.classify` -- input validation and the vectorized classification.
* :mod:`~dustmap.model.outcome` -- classification plus products of every branch.
* :mod:`~dustmap.model.scalar` -- the scalar path of classify/outcome for one collision.
* :mod:`~dustmap.model.pairs` -- :class:`~dustmap.Pairs`: fixed pairs, new velocities.
* :mod:`~dustmap.model.kernel` -- the optional compiled kernel for large batches
  (``dustmap[fast]``; ``kernel_source`` generates it from the rule tables,
  ``kernel_forms`` its guarded comparisons, ``kernel_template`` its fixed
  lines, ``kernel_batch`` runs a batch, ``kernel_pairs`` is the compiled pass
  of Pairs).

Helpers: :mod:`~dustmap.model.xmath` (functions bit-identical on floats and
arrays), :mod:`~dustmap.model.conditions` (the language of the rule tables),
:mod:`~dustmap.model.polygon` (the Exp 18 polygon), :mod:`~dustmap.model.pending`
(fields of a result object made on first access: the scalar path's Outcome).
"""
