% Durations of one part: a part's own `durations` win over the model's, its
% verb first, then its kind (docs/reference.md, Real jobs). The model's
% durations are resources.lp's, for the steps no part's own entry names.
%
% Reads:
%   step_part(S,X), step_verb(S,V), step_kind(S,K), part_verb_duration(X,V,D),
%   part_kind_duration(X,K,D)
% Defines:
%   own_ticks(S)       step S lasts what its part's own durations say
%   dur(S,D)           (also) step S lasts D ticks

% Define
own_verb(S)  :- step_part(S,X), step_verb(S,V), part_verb_duration(X,V,_).
own_ticks(S) :- own_verb(S).
own_ticks(S) :- step_part(S,X), step_kind(S,K), part_kind_duration(X,K,_).
dur(S,D) :- step_part(S,X), step_verb(S,V), part_verb_duration(X,V,D).
dur(S,D) :- step_part(S,X), step_kind(S,K), part_kind_duration(X,K,D), not own_verb(S).
