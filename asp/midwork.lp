% Mid-work starts: primitives still under way at the start, and parts already
% in an arm's hand (docs/replan.md, "The state at a tick"). The start state
% holds the effects of a primitive under way; its arm, its place, its part
% and a tool it releases stay busy until the tick it ends.
%
% Reads:
%   busy_until(A,U), place_until(P,U), part_until(X,U), unfix_until(X,U), tool_until(K,U),
%   init_carries(A,X), resume(X,B), seq(X,N,L,C), put(C), start(A,J,t), run(A,J,t),
%   place_of(J,P), step_part(S,X), touch(S,X), guards(Y,X)
% Defines:
%   carrying(A,S,-1)   arm A starts out carrying the part that step S sets down (carrying.lp)
%   busy(A,t)          (also) arm A is still running a primitive under way at tick t

% Define
carrying(A,act(X,B),-1) :- init_carries(A,X), resume(X,B), seq(X,B,_,C), put(C).

#program step(t).

% Define
busy(A,t) :- busy_until(A,U), t < U.

% Test
% an arm under way starts nothing before it ends (moves.lp keeps its moves after it)
:- start(A,_,t), busy_until(A,U), t < U.
% no other arm works where, or on what, a primitive under way still works (R4, R6)
:- run(_,J,t), place_of(J,P), place_until(P,U), t < U.
:- start(_,S,t), step_part(S,X), part_until(X,U), t < U.
% a unit being taken off blocks what it guards until the take ends (R5)
:- start(_,S,t), touch(S,X), guards(Y,X), unfix_until(Y,U), t < U.
% a tool being put back is in the rack only when its release ends (R2)
:- start(_,acq(K),t), tool_until(K,U), t < U.
