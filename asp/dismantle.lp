% Dismantle sets: which units must be out of the way before each goal's target
% can be reached (seed 4.1: "dismantling only those component units required").
%
% Reads:
%   comes_before(Y,X)  Y must be out of the way before X can be reached
%   target(G,X)        goal G acts on unit X
% Defines:
%   before(Y,X)        Y comes before X, directly or transitively
%   needed(G,U)        U is in the dismantle set of goal G
%   blocker(U)         U is in the dismantle set of some goal

% Define
before(Y,X) :- comes_before(Y,X).
before(Y,X) :- before(Y,Z), comes_before(Z,X).

needed(G,U) :- target(G,X), before(U,X).
blocker(U)  :- needed(_,U).
