% Faults from a mid-work start (docs/replan.md): a lost arm does nothing from
% the start on, and no act on a stuck unit happens. The facts already leave a
% lost arm out of every part's arms (no `may_act`), so it is allowed no step;
% here it is kept from tool changes too.
%
% Reads:
%   lost(A), stuck(X), step(S), start(A,J,t)
% Defines:
%   (constraints only)

% Test
% a goal that needs an act on a stuck unit has no plan (the replanner drops it first)
:- step(act(X,_)), stuck(X).

#program step(t).

% Test
% a lost arm starts nothing, not even a release or an acquire
:- start(A,_,t), lost(A).
