% Access: a part is touched only while nothing that guards it is attached (R5).
% Since every part comes off and goes back at most once, R5 becomes fixed
% precedences between steps.
%
% Reads:
%   before(Y,X), target(G,U), replacement(G,R), touch(S,X), off(X,S), on(X,S), init_status(X,S)
% Defines:
%   guards(Y,X)        while Y is attached, X cannot be touched
%   prec(S1,S2)        S1 ends before S2 starts

% Define
guards(Y,X) :- before(Y,X).
guards(Y,R) :- replacement(G,R), target(G,U), before(Y,U).
guards(U,R) :- replacement(G,R), target(G,U).
% the replacement guards whatever its target guarded, another goal's replacement included
guards(R,X) :- replacement(G,R), target(G,U), guards(U,X), X != R.

prec(S0,S) :- touch(S,X), guards(Y,X), off(Y,S0).
prec(S,S1) :- touch(S,X), guards(Y,X), on(Y,S1).

% Test
% a guard that stays attached makes the part unreachable
:- touch(_,X), guards(Y,X), init_status(Y,attached), not off(Y,_).
